//! The README's pictures are the demo's: rendered again from the demo's run (the 700 mm two-branch
//! prototype, the paper's experiment as the demo runs it) they must equal the checked-in files pixel for pixel (up to
//! anti-aliasing noise: another CPU's SIMD kernels may round differently), so a change to any
//! stage or to the rendering that the pictures would show fails here until they are regenerated
//! with `APPG_UPDATE_PICTURES=1 cargo test --test readme_pictures`.

use appg::lattice::WeaveDensity;
use appg::monitor::Monitor;
use appg::pipeline::{self, PipelineOptions};
use appg::prototype::{Preset, PrototypeOptions};
use appg::render::{field_picture, lattice_picture, skeleton_picture, Picture};
use std::path::Path;

#[test]
fn the_readme_pictures_are_the_demos() {
    let mesh = Preset::TwoBranch
        .build(&PrototypeOptions::default(), &Monitor::none())
        .unwrap();
    let r = pipeline::run(&mesh, &PipelineOptions::paper_experiment(WeaveDensity::Full)).unwrap();
    let pictures: [(&str, Picture); 3] = [
        ("demo-lattice.png", lattice_picture(&r.path.visits).unwrap()),
        ("demo-skeleton.png", skeleton_picture(&r.layers, &r.graph).unwrap()),
        (
            "demo-field.png",
            field_picture(&mesh, &r.field.values, &r.layers).unwrap(),
        ),
    ];
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs");
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let update = std::env::var_os("APPG_UPDATE_PICTURES").is_some_and(|v| v == "1");
    let mut stale = Vec::new();
    for (name, picture) in pictures {
        assert!(
            readme.contains(&format!("(docs/{name})")),
            "the README shows docs/{name}"
        );
        let mut png = Vec::new();
        picture.write_png(&mut png).unwrap();
        let file = docs.join(name);
        if update {
            std::fs::write(&file, &png).unwrap();
        } else {
            let differing = std::fs::read(&file).ok().and_then(|old| differing_pixels(&old, &png));
            if differing.is_none_or(|n| n > NOISE_PIXELS) {
                stale.push((name, differing));
            }
        }
    }
    assert!(
        stale.is_empty(),
        "{stale:?} (file, pixels that differ) in docs/ are not the demo's any more: regenerate them with \
         `APPG_UPDATE_PICTURES=1 cargo test --test readme_pictures`"
    );
}

/// Pixels that may differ by rounding alone; a changed count in a subtitle changes hundreds.
const NOISE_PIXELS: usize = 20;

/// Pixels of two PNGs of the same size that differ by more than 2 in some channel (None: sizes
/// differ or one is not a PNG).
fn differing_pixels(a: &[u8], b: &[u8]) -> Option<usize> {
    let (a, b) = (
        tiny_skia::Pixmap::decode_png(a).ok()?,
        tiny_skia::Pixmap::decode_png(b).ok()?,
    );
    if (a.width(), a.height()) != (b.width(), b.height()) {
        return None;
    }
    let far = |(p, q): (&[u8], &[u8])| p.iter().zip(q).any(|(x, y)| x.abs_diff(*y) > 2);
    Some(a.data().chunks(4).zip(b.data().chunks(4)).filter(|&pq| far(pq)).count())
}
