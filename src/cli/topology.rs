//! `appg topology`: the paper's analytical tool for the topological type of an input.

use appg::pipeline::{self, PipelineOptions};
use appg::{Mesh, Result};
use std::path::Path;

pub fn run(mesh: &Path, options: &PipelineOptions, json: bool) -> Result<()> {
    let mesh = Mesh::load(mesh)?;
    let (layers, _, report) = pipeline::topology(&mesh, options)?;
    let class = serde_json::to_value(report.class).unwrap_or_default();
    if json {
        let mut value = serde_json::json!({
            "branches": report.n_branches,
            "joints": report.n_joints,
            "leaves": report.n_leaves,
            "cycles": report.cycles.len(),
            "class": class,
            "layers": layers.curves.len(),
        });
        if let (Some(obj), Ok(serde_json::Value::Object(full))) = (value.as_object_mut(), serde_json::to_value(&report))
        {
            obj.insert("report".into(), serde_json::Value::Object(full));
        }
        println!("{value}");
    } else {
        println!("class:    {}", class.as_str().unwrap_or("?"));
        println!("branches: {}", report.n_branches);
        println!("joints:   {} (curves {:?})", report.n_joints, report.joints);
        println!("leaves:   {}", report.n_leaves);
        println!("roots:    {}", report.n_roots);
        println!("depth:    {}", report.depth);
        println!("cycles:   {}", report.cycles.len());
        for (i, c) in report.cycles.iter().enumerate() {
            println!("  cycle {i}: curves {c:?}");
        }
        println!(
            "layers:   {} curves on {} levels",
            layers.curves.len(),
            layers.levels.len()
        );
    }
    Ok(())
}
