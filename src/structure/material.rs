//! The options of the structure check: the strut material, its section, the loads and the
//! pass criterion. Units throughout the stage: mm, N, MPa (N/mm^2); densities in kg/m^3 and
//! gravity in m/s^2 as datasheets give them.

use crate::error::{invalid_arg, require_positive, Result};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Elastic constants and density of a strut material (in JSON, fields missing take PLA's values).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Properties {
    /// Young's modulus E (MPa).
    pub young_modulus: f64,
    /// Shear modulus G (MPa); isotropic materials have G = E / (2 (1 + nu)).
    pub shear_modulus: f64,
    /// Density (kg/m^3).
    pub density: f64,
}

impl Properties {
    /// Extruded PLA as FrameFab/Choreo model it (`yijiangh/choreo`, `FiberPrintPARM.h`; see
    /// /work/shared/reference/robot-cell.md section 1): E 3457 MPa, G 1294 MPa (nu 0.335),
    /// rho 1210 kg/m^3.
    pub const PLA: Properties = Properties {
        young_modulus: 3457.0,
        shear_modulus: 1294.0,
        density: 1210.0,
    };
    /// Extruded ABS: Stratasys P400 ABS for FDM (FDM 2000 manual, appendix M1, ASTM tests): tensile
    /// modulus 360,000 psi = 2482 MPa, specific gravity 1.05; Poisson's ratio 0.41 (makeitfrom.com,
    /// unfilled ABS), so G = E / 2.82 = 880 MPa.
    pub const ABS: Properties = Properties {
        young_modulus: 2482.0,
        shear_modulus: 880.0,
        density: 1050.0,
    };

    /// Refuses constants no solid has, naming the field (`prefix` locates the struct).
    fn validate(&self, prefix: &str) -> Result<()> {
        let e = self.young_modulus;
        // Stiffer than diamond (1.2e6 MPa) is a unit mistake (Pa for MPa).
        if !(e.is_finite() && e > 0.0 && e <= 1.2e6) {
            return invalid_arg!("{prefix}young_modulus must be in (0, 1.2e6] MPa, got {e}");
        }
        // 0 <= nu <= 0.5 for the isotropic solids extruded struts are modelled as.
        let g = self.shear_modulus;
        if !(g.is_finite() && g >= e / 3.0 && g <= e / 2.0) {
            return invalid_arg!(
                "{prefix}shear_modulus must lie between E/3 and E/2 ({} and {} MPa: Poisson's ratio 0 to 0.5), got {g}",
                e / 3.0,
                e / 2.0
            );
        }
        // Denser than osmium (22,590 kg/m^3) is a unit mistake.
        let rho = self.density;
        if !(rho.is_finite() && rho > 0.0 && rho <= 23_000.0) {
            return invalid_arg!("{prefix}density must be in (0, 23000] kg/m^3, got {rho}");
        }
        Ok(())
    }
}

impl Default for Properties {
    fn default() -> Self {
        Properties::PLA
    }
}

/// The strut material: a preset or explicit constants (JSON `"pla"`, `"abs"` or
/// `{"custom": {"young_modulus": .., "shear_modulus": .., "density": ..}}`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Material {
    #[default]
    Pla,
    Abs,
    Custom(Properties),
}

impl Material {
    pub fn properties(&self) -> Properties {
        match self {
            Material::Pla => Properties::PLA,
            Material::Abs => Properties::ABS,
            Material::Custom(p) => *p,
        }
    }
}

/// Parameters of the structure check (in JSON, fields missing take their defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StructureOptions {
    /// The struts' section is solid and circular, of the lattice's `strut_diameter` (read from the
    /// lattice analysed, not set twice).
    pub material: Material,
    /// Largest node displacement a state may have (mm): pb-construction's `TRANS_TOL` of 1.5 mm
    /// (FrameFab uses 2 mm, conmech 1 mm).
    pub tolerance: f64,
    /// Gravitational acceleration (m/s^2) in lattice coordinates; z is up from the build plate.
    pub gravity: [f64; 3],
    /// A force (N) the nozzle pushes on the newest node of every state; none by default.
    pub nozzle_force: Option<[f64; 3]>,
    /// Also check the state after every strut of each layer, not only after each layer. Costs one
    /// factorisation per strut (thousands on the prototypes instead of tens).
    pub strut_states: bool,
}

impl Default for StructureOptions {
    fn default() -> Self {
        StructureOptions {
            material: Material::Pla,
            tolerance: 1.5,
            gravity: [0.0, 0.0, -9.81],
            nozzle_force: None,
            strut_states: false,
        }
    }
}

impl StructureOptions {
    /// Refuses parameters no print could have, naming the field.
    pub fn validate(&self) -> Result<()> {
        if let Material::Custom(p) = &self.material {
            p.validate("material.custom.")?;
        }
        require_positive("tolerance", self.tolerance)?;
        if self.tolerance > 1000.0 {
            return invalid_arg!("tolerance must be at most 1000 mm, got {}", self.tolerance);
        }
        check_vector("gravity", self.gravity, 100.0, "m/s^2")?;
        if let Some(f) = self.nozzle_force {
            check_vector("nozzle_force", f, 1000.0, "N")?;
        }
        Ok(())
    }

    /// The self-weight per length (N/mm) of a strut of `diameter` mm: rho A g.
    pub fn strut_weight(&self, diameter: f64) -> Vector3<f64> {
        let rho_per_mm3 = self.material.properties().density * 1e-9;
        let area = std::f64::consts::PI * diameter.powi(2) / 4.0;
        Vector3::from(self.gravity) * (rho_per_mm3 * area)
    }
}

/// A finite vector of at most `max` in length.
fn check_vector(name: &str, v: [f64; 3], max: f64, unit: &str) -> Result<()> {
    let norm = Vector3::from(v).norm();
    if !(v.iter().all(|x| x.is_finite()) && norm <= max) {
        return invalid_arg!("{name} must be finite and at most {max} {unit} long, got {v:?}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[test]
    fn presets_are_isotropic_solids_with_their_cited_constants() {
        for (m, e, nu) in [(Material::Pla, 3457.0, 0.335), (Material::Abs, 2482.0, 0.41)] {
            let p = m.properties();
            assert_eq!(p.young_modulus, e);
            let poisson = p.young_modulus / (2.0 * p.shear_modulus) - 1.0;
            assert!((poisson - nu).abs() < 2e-3, "{m:?}: nu {poisson}");
            p.validate("").unwrap();
        }
    }

    #[test]
    fn json_takes_presets_custom_constants_and_refuses_unknown_fields() {
        let o: StructureOptions = serde_json::from_str(r#"{"material": "abs", "tolerance": 2}"#).unwrap();
        assert_eq!((o.material, o.tolerance), (Material::Abs, 2.0));
        let o: StructureOptions =
            serde_json::from_str(r#"{"material": {"custom": {"young_modulus": 3000, "shear_modulus": 1100}}}"#)
                .unwrap();
        let p = o.material.properties();
        assert_eq!((p.young_modulus, p.shear_modulus, p.density), (3000.0, 1100.0, 1210.0));
        o.validate().unwrap();
        assert!(serde_json::from_str::<StructureOptions>(r#"{"tolerence": 2}"#).is_err());
        assert!(serde_json::from_str::<StructureOptions>(r#"{"material": "steel"}"#).is_err());
        let back: StructureOptions = serde_json::from_value(serde_json::to_value(&o).unwrap()).unwrap();
        assert_eq!(back, o);
    }

    #[test]
    fn strut_weight_is_rho_a_g() {
        // PLA, 2 mm: 1210e-9 kg/mm^3 * pi mm^2 * 9.81 m/s^2 = 3.729e-5 N/mm.
        let w = StructureOptions::default().strut_weight(2.0);
        assert!((w.z + 1210e-9 * std::f64::consts::PI * 9.81).abs() < 1e-18 && w.x == 0.0 && w.y == 0.0);
    }

    #[test]
    fn bad_values_are_refused_naming_the_field() {
        let custom = |young_modulus, shear_modulus, density| {
            Material::Custom(Properties {
                young_modulus,
                shear_modulus,
                density,
            })
        };
        let cases = [
            (
                StructureOptions {
                    tolerance: -1.0,
                    ..Default::default()
                },
                "tolerance",
            ),
            (
                StructureOptions {
                    gravity: [0.0, 0.0, f64::INFINITY],
                    ..Default::default()
                },
                "gravity",
            ),
            (
                StructureOptions {
                    gravity: [0.0, 0.0, -9810.0],
                    ..Default::default()
                },
                "gravity",
            ),
            (
                StructureOptions {
                    nozzle_force: Some([f64::NAN, 0.0, 0.0]),
                    ..Default::default()
                },
                "nozzle_force",
            ),
            (
                StructureOptions {
                    material: custom(3.457e9, 1.294e9, 1210.0),
                    ..Default::default()
                },
                "young_modulus",
            ),
            (
                StructureOptions {
                    material: custom(3457.0, 3457.0, 1210.0),
                    ..Default::default()
                },
                "shear_modulus",
            ),
            (
                StructureOptions {
                    material: custom(3457.0, 1294.0, 0.0),
                    ..Default::default()
                },
                "density",
            ),
        ];
        for (o, field) in cases {
            match o.validate() {
                Err(Error::InvalidArgument(m)) => assert!(m.contains(field), "{m}"),
                other => panic!("{o:?} gave {other:?}"),
            }
        }
        StructureOptions {
            gravity: [0.0; 3],
            nozzle_force: Some([0.0, 0.0, -0.5]),
            ..Default::default()
        }
        .validate()
        .unwrap();
    }
}
