//! A robot program's moves, whatever the controller language: one linear move per visit in the
//! exports' reference frame, or the program a robot cell simulation ran (its start axes, the
//! orientations it chose, its lifts, joint transfers and descents, and the configuration of every
//! pose). KRL and RAPID write the same moves, so the two programs cannot drift apart.

use super::{check_visits, rotation};
use crate::error::{Error, Result};
use crate::path::Visit;
use crate::robot::opw::Configuration;
use crate::robot::{MotionKind, Simulation};
use nalgebra::Isometry3;

/// How the arm arrives at the end of a simulated move: the quadrants of A1, A4 and A6
/// ([`Simulation::quadrants`]), the IK branch and the sign of A5.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Arrival {
    pub quadrants: [i32; 3],
    pub config: Configuration,
    pub a5_negative: bool,
}

/// One move of a program.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Move {
    /// Linear move to a nozzle pose (part coordinates) at `speed` m/s, extruding or not, then a
    /// dwell (s); `arrival` when the move was simulated.
    Lin {
        pose: Isometry3<f64>,
        speed: f64,
        extrude: bool,
        dwell: f64,
        arrival: Option<Arrival>,
    },
    /// Joint move to axis values A1..A6 (deg), extruder off.
    Joint([f64; 6]),
}

impl Move {
    pub fn extrudes(&self) -> bool {
        matches!(self, Move::Lin { extrude: true, .. })
    }
}

/// The moves of one program, and for a simulated one where it starts and the placement it assumed.
pub(crate) struct Moves {
    pub moves: Vec<Move>,
    /// The simulated first pose (A1..A6, deg): the program's joint start instead of a home.
    pub start: Option<[f64; 6]>,
    /// X, Y, Z, A, B, C of the part's base frame in the robot's, and whether it was automatic.
    pub placement: Option<([f64; 6], bool)>,
}

impl Moves {
    /// One linear move per visit, the nozzle in [`rotation::tool_frame`] about its axis.
    pub fn of_visits(visits: &[Visit]) -> Result<Moves> {
        check_visits(visits)?;
        let moves = visits
            .iter()
            .map(|v| {
                Ok(Move::Lin {
                    pose: Isometry3::from_parts(v.position.coords.into(), rotation::tool_frame(&v.tool_axis)?.into()),
                    speed: v.speed,
                    extrude: v.extrude,
                    dwell: v.dwell,
                    arrival: None,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Moves {
            moves,
            start: None,
            placement: None,
        })
    }

    /// The program `simulation` ran for `visits` (the path it simulated).
    pub fn simulated(visits: &[Visit], simulation: &Simulation) -> Result<Moves> {
        check_visits(visits)?;
        let start = simulation
            .first_joints_deg()
            .ok_or_else(|| Error::EmptyResult("the simulation has no sample to start from".into()))?;
        let samples = &simulation.samples;
        let mut moves = Vec::with_capacity(simulation.motions.len());
        for (m, &end) in simulation.motions.iter().zip(&simulation.motion_end_sample) {
            let visit = visits.get(m.visit as usize).ok_or_else(|| {
                Error::InvalidArgument(format!(
                    "the simulation serves visit {}, the path has {}: export the path it simulated",
                    m.visit,
                    visits.len()
                ))
            })?;
            let end = end as usize;
            let joints_deg = samples.joints_of(end);
            moves.push(match m.kind {
                MotionKind::Transfer => Move::Joint(joints_deg),
                kind => Move::Lin {
                    pose: m.to,
                    speed: m.speed / 1000.0,
                    extrude: kind == MotionKind::Print,
                    dwell: if kind == MotionKind::Print { visit.dwell } else { 0.0 },
                    arrival: Some(Arrival {
                        quadrants: simulation.quadrants(end),
                        config: Configuration(samples.config[end]),
                        a5_negative: joints_deg[4] < 0.0,
                    }),
                },
            });
        }
        let b = simulation.placement.base;
        Ok(Moves {
            moves,
            start: Some(start),
            placement: Some(([b.x, b.y, b.z, b.a, b.b, b.c], simulation.placement.automatic)),
        })
    }

    /// The largest approximate-positioning distance that rounds no corner by more than half of
    /// either move meeting there (mm): half the shortest linear move. `None` with no linear move.
    pub fn approximation_limit(&self) -> Option<f64> {
        let mut previous: Option<nalgebra::Vector3<f64>> = None;
        let mut shortest = f64::INFINITY;
        for m in &self.moves {
            match m {
                Move::Lin { pose, .. } => {
                    let p = pose.translation.vector;
                    if let Some(q) = previous {
                        let length = (p - q).norm();
                        // Coincident poses are a pure reorientation, which C_DIS does not round.
                        if length > 1e-6 {
                            shortest = shortest.min(length);
                        }
                    }
                    previous = Some(p);
                }
                Move::Joint(_) => previous = None,
            }
        }
        shortest.is_finite().then_some(shortest / 2.0)
    }
}

/// An approximate-positioning distance the program can use: the requested `distance` (mm), at
/// most `limit`; with the note a program header should carry when it was lowered.
pub(crate) fn bounded_approximation(distance: f64, limit: Option<f64>) -> (f64, Option<String>) {
    match limit {
        Some(limit) if distance > limit => (
            limit,
            Some(format!(
                "approximation {distance:.3} mm asked, {limit:.3} mm used: half the shortest move"
            )),
        ),
        _ => (distance, None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::test_data::visits;

    #[test]
    fn visits_give_one_linear_move_each() {
        let v = visits();
        let m = Moves::of_visits(&v).unwrap();
        assert_eq!(m.moves.len(), v.len());
        assert!(m.start.is_none() && m.placement.is_none());
        let extruding = m.moves.iter().filter(|m| m.extrudes()).count();
        assert_eq!(extruding, v.iter().filter(|v| v.extrude).count());
    }

    #[test]
    fn the_approximation_is_bounded_by_half_the_shortest_move() {
        let v = visits();
        let m = Moves::of_visits(&v).unwrap();
        let shortest = v
            .windows(2)
            .map(|w| (w[1].position - w[0].position).norm())
            .filter(|&l| l > 1e-6)
            .fold(f64::INFINITY, f64::min);
        let limit = m.approximation_limit().unwrap();
        assert!((limit - shortest / 2.0).abs() < 1e-12);
        let (used, note) = bounded_approximation(limit * 3.0, Some(limit));
        assert_eq!(used, limit);
        assert!(note.unwrap().contains("half the shortest move"));
        assert_eq!(bounded_approximation(limit / 2.0, Some(limit)), (limit / 2.0, None));
        // A joint move breaks the chain: no linear segment spans it.
        let joints = Moves {
            moves: vec![m.moves[0], Move::Joint([0.0; 6]), m.moves[1]],
            start: None,
            placement: None,
        };
        assert_eq!(joints.approximation_limit(), None);
    }
}
