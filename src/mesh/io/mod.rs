//! Mesh files: OBJ, PLY (ascii and binary little endian), STL (ascii and binary).
