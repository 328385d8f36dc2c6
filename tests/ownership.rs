//! The two bugs of parameter copies (issue 11), through the whole pipeline: a quantity two stages
//! need is read from the stage that owns it.

use appg::heat_method::{FieldKind, LayerSpacing};
use appg::path::ViolationKind;
use appg::pipeline::{self, PipelineOptions};
use appg::prototype::{self, PrototypeOptions};

/// The lattice's strut range is what the path's report checks: a user range set once reaches
/// both, so the narrower range gives a lattice inside it.
#[test]
fn a_strut_range_set_on_the_lattice_is_the_range_the_path_checks() {
    let mesh = prototype::two_branch(&PrototypeOptions::default()).unwrap();
    let mut options = PipelineOptions::default();
    options.lattice.strut_min = 14.0;
    let r = pipeline::run(&mesh, &options).unwrap();
    let out_of_range: Vec<_> = r
        .path
        .report
        .violations
        .iter()
        .filter(|v| matches!(v.kind, ViolationKind::LengthOutOfRange { .. }))
        .collect();
    assert!(
        out_of_range.is_empty(),
        "{} struts out of 14..80 mm: {:?}",
        out_of_range.len(),
        &out_of_range[..out_of_range.len().min(3)]
    );
    assert!(r.path.report.strut_lengths_mm.iter().all(|&l| l >= 14.0));
    assert_eq!(
        r.path.lattice_options.strut_min, 14.0,
        "the path records the range it checked"
    );
    assert!(
        r.path.report.is_printable(),
        "{:?}",
        &r.path.report.violations[..r.path.report.violations.len().min(3)]
    );
    // The default range: some struts are between 10 and 14 mm, so the setting did something.
    let default = pipeline::run(&mesh, &PipelineOptions::default()).unwrap();
    assert!(default.path.report.strut_lengths_mm.iter().any(|&l| l < 14.0));
}

/// With a layer count, the field resolves the one interval that it rounds its sinks to and that
/// the slicer cuts at: every sink of the equalised field lies on a slicing level.
#[test]
fn with_a_layer_count_every_sink_of_the_equalised_field_is_a_slicing_level() {
    let mesh = prototype::multi_level(&PrototypeOptions::default()).unwrap();
    for count in [30, 17] {
        let mut options = PipelineOptions::default();
        options.field.spacing = LayerSpacing::Count(count);
        let (layers, _, _) = pipeline::topology(&mesh, &options).unwrap();
        let r = pipeline::run(&mesh, &options).unwrap();
        assert_eq!(r.field.kind, FieldKind::Equalised);
        let top = r.raw_layers.levels.last().copied().unwrap();
        let interval = r.field.layer_interval;
        for (i, v) in r.field.sink_values.iter().enumerate() {
            let nearest = r
                .raw_layers
                .levels
                .iter()
                .map(|l| (l - v).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest <= 1e-9 * top,
                "count {count}: sink {i} at {v} is {nearest} mm from every level"
            );
        }
        assert_eq!(
            r.raw_layers.levels.len(),
            count as usize,
            "count {count}: that many levels"
        );
        assert!((top - (count - 1) as f64 * interval).abs() <= 1e-9 * top);
        assert_eq!(
            layers.levels, r.raw_layers.levels,
            "the topology report slices the same levels"
        );
    }
}
