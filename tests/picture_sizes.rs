//! Every picture, and result.json's layer section, stays within its size bound on a large input
//! (issue 14): a 300k-vertex tube with 320 layer curves, and a 300k-visit path. A test of sizes,
//! not of time.

use appg::export::json::{LayersApart, LayersSection};
use appg::heat_method::analytic::cylinder;
use appg::lattice::StrutKind;
use appg::path::Visit;
use appg::render::{field_picture, lattice_picture, skeleton_picture, Item, Picture};
use appg::slicing::{slice, SliceOptions};
use nalgebra::{Point3, Vector3};

/// The bound of the module `render`: vectors within 4 MB plus images within the panel area.
const MAX_BYTES: usize = 10_000_000;

fn sizes(picture: &Picture) -> (usize, usize, String) {
    let (mut png, mut svg) = (Vec::new(), Vec::new());
    picture.write_png(&mut png).unwrap();
    picture.write_svg(&mut svg).unwrap();
    (png.len(), svg.len(), String::from_utf8(svg).unwrap())
}

#[test]
fn pictures_of_a_300k_vertex_run_stay_within_their_bounds() {
    // 20 mm x 160 mm tube, edges of 0.19 mm: over 300k vertices.
    let tube = cylinder(10.0, 160.0, 0.19).unwrap();
    let mesh = &tube.mesh;
    assert!(mesh.n_vertices() >= 300_000, "{} vertices", mesh.n_vertices());
    let layers = slice(mesh, &tube.exact, 0.5, &SliceOptions::default()).unwrap();
    assert!(layers.curves.len() >= 300, "{} curves", layers.curves.len());
    let points: usize = layers.curves.iter().map(|c| c.points.len()).sum();

    let field = field_picture(mesh, &tube.exact, &layers).unwrap();
    let (png, svg_len, svg) = sizes(&field);
    println!(
        "field: {} items, PNG {png} B, SVG {svg_len} B ({points} curve points)",
        field.items.len()
    );
    assert!(
        png <= MAX_BYTES && svg_len <= MAX_BYTES,
        "field PNG {png} B, SVG {svg_len} B"
    );
    assert_eq!(svg.matches("<polygon").count(), 0, "no element per triangle");
    assert!(svg.matches("<image").count() <= 2, "one raster per panel at most");
    // Thinned to a pixel: far fewer points drawn than the curves hold (2 panels of each).
    let drawn: usize = field
        .items
        .iter()
        .map(|i| match i {
            Item::Line { points, .. } => points.len(),
            _ => 0,
        })
        .sum();
    assert!(drawn < points / 2, "{drawn} points drawn of {points}");

    // result.json keeps the curves' scalars and names the companion of their points: its layer
    // section grows with the number of curves, not with the mesh.
    let json_len = |section| serde_json::to_vec(&section).unwrap().len();
    let apart = json_len(LayersSection::Apart(LayersApart::of(&layers)));
    let inline = json_len(LayersSection::Inline(&layers));
    println!("result.json layers: {apart} B apart, {inline} B inline ({points} points)");
    assert!(
        apart <= 300 * layers.curves.len() + 10_000,
        "{apart} B for {} curves",
        layers.curves.len()
    );
    assert!(inline > 10 * apart, "inline {inline} B, apart {apart} B");

    let graph = appg::graph_gen::build(mesh, &tube.exact, &layers).unwrap();
    let skeleton = skeleton_picture(&layers, &graph).unwrap();
    let (png, svg_len, _) = sizes(&skeleton);
    println!("skeleton: {} items, PNG {png} B, SVG {svg_len} B", skeleton.items.len());
    assert!(
        png <= MAX_BYTES && svg_len <= MAX_BYTES,
        "skeleton PNG {png} B, SVG {svg_len} B"
    );
}

#[test]
fn a_300k_visit_lattice_picture_is_one_image_within_its_bound() {
    // A helix of 300k moves round a 100 mm cylinder, alternately printed and travelled.
    let visits: Vec<Visit> = (0..300_000u32)
        .map(|i| {
            let a = i as f64 * 0.05;
            Visit {
                node: i,
                position: Point3::new(50.0 * a.cos(), 50.0 * a.sin(), 0.002 * i as f64),
                tool_axis: -Vector3::z(),
                kind: if i % 3 == 0 {
                    StrutKind::Travel
                } else {
                    StrutKind::Horizontal
                },
                extrude: i % 3 != 0,
                speed: 0.03,
                dwell: 0.0,
            }
        })
        .collect();
    let picture = lattice_picture(&visits).unwrap();
    let (png, svg_len, svg) = sizes(&picture);
    println!("lattice: {} items, PNG {png} B, SVG {svg_len} B", picture.items.len());
    assert!(
        png <= MAX_BYTES && svg_len <= MAX_BYTES,
        "lattice PNG {png} B, SVG {svg_len} B"
    );
    assert_eq!(svg.matches("<image").count(), 1, "900k lines are drawn into one image");
    assert!(picture.items.len() < 100, "{} items", picture.items.len());
}
