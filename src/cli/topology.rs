//! `appg topology`: the paper's analytical tool for the topological type of an input.

use appg::pipeline::{self, PipelineOptions};
use appg::{Mesh, Result};
use std::path::Path;

pub fn run(mesh: &Path, options: &PipelineOptions, json: bool) -> Result<()> {
    let mesh = Mesh::load(mesh)?;
    let (layers, _, report) = pipeline::topology(&mesh, options)?;
    let class = serde_json::to_value(report.class).unwrap_or_default();
    // A root above the plate's level has nothing beneath it: the field has a local minimum there.
    let cups: Vec<u32> = (report.roots.iter().copied())
        .filter(|&r| layers.curves.get(r as usize).is_some_and(|c| c.level_index > 0))
        .collect();
    if json {
        let mut value = serde_json::json!({
            "branches": report.n_branches,
            "joints": report.n_joints,
            "leaves": report.n_leaves,
            "cycles": report.cycles.len(),
            "class": class,
            "layers": layers.curves.len(),
            "cups": cups,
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
        for &c in &cups {
            let curve = &layers.curves[c as usize];
            // Whole millimetres, without a "-0".
            let at = curve.centre.map(|x| x.round() + 0.0);
            println!(
                "  curve {c} (level {}, near ({}, {}, {}) mm) has nothing beneath it: a cup in the surface that a \
                 print from the plate up cannot reach (appg run refuses it; fill or smooth the crotch)",
                curve.level_index, at.x, at.y, at.z
            );
        }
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
