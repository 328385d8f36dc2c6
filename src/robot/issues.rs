//! Every problem the simulation finds, as records: one per kind (and joint) per stretch of
//! consecutive samples of one move, never only the first; plus a summary line per kind.

use crate::options::Vocabulary;
use serde::{Deserialize, Serialize};

/// What went wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IssueKind {
    /// No IK solution: the nozzle pose is beyond the arm's reach (margin: mm outside).
    OutOfReach,
    /// A joint beyond its absolute limit (margin: deg, negative).
    JointLimit,
    /// A joint within the required margin of its limit (deg).
    NearJointLimit,
    /// |A5| below the required margin (deg): A4 and A6 race near the wrist singularity.
    WristSingularity,
    /// A3 within the required margin of the stretched elbow (deg).
    ElbowSingularity,
    /// The wrist centre within the required distance of the A1 axis (mm).
    ShoulderSingularity,
    /// The arm changes configuration: impossible in a LIN (error), a PTP travel is fine (warning).
    ConfigurationChange,
    /// A joint faster than the allowed share of its limit at the programmed speed (margin: the
    /// share less the allowed one).
    JointSpeed,
    /// A joint moves more per mm of path than allowed (margin: deg/mm over).
    JointStep,
    /// The nozzle hits a printed strut (margin: clearance, mm, negative).
    NozzleCollision,
    /// The forearm, wrist or upper arm hits the printed part (mm).
    ArmCollision,
    /// The arm or the nozzle goes below the plate (mm).
    PlateCollision,
}

impl IssueKind {
    pub const ALL: [IssueKind; 12] = [
        IssueKind::OutOfReach,
        IssueKind::JointLimit,
        IssueKind::NearJointLimit,
        IssueKind::WristSingularity,
        IssueKind::ElbowSingularity,
        IssueKind::ShoulderSingularity,
        IssueKind::ConfigurationChange,
        IssueKind::JointSpeed,
        IssueKind::JointStep,
        IssueKind::NozzleCollision,
        IssueKind::ArmCollision,
        IssueKind::PlateCollision,
    ];

    /// What usually fixes it.
    pub fn fix(self) -> &'static str {
        match self {
            IssueKind::OutOfReach => "place the part nearer the arm (automatic placement), scale it down or use a longer arm",
            IssueKind::JointLimit | IssueKind::NearJointLimit => {
                "rotate the nozzle about its axis (free rotation), re-place or turn the part"
            }
            IssueKind::WristSingularity => "tilt the nozzle away from the forearm axis or re-place the part",
            IssueKind::ElbowSingularity => "move the part nearer the arm: the elbow is stretched",
            IssueKind::ShoulderSingularity => "move the part away from the A1 axis",
            IssueKind::ConfigurationChange => {
                "re-place the part so the run stays on one side of the singularity, or break the run with a PTP travel"
            }
            IssueKind::JointSpeed => "lower the speed of this move or keep the wrist away from A5 = 0",
            IssueKind::JointStep => "the path bends the wrist sharply here: tilt or rotate the nozzle, or re-place the part",
            IssueKind::NozzleCollision => {
                "the nozzle hits a strut printed before: tilt the nozzle, change the print order or use a slimmer nozzle"
            }
            IssueKind::ArmCollision => "turn the part so the arm reaches this branch from the side away from printed ones",
            IssueKind::PlateCollision => "raise the part on a riser or move it away from the arm's base",
        }
    }

    /// What usually fixes it where the worst sample is to `other` while the move lays `strut`:
    /// the nozzle against the strut it is laying is no strut printed before (a downward strut
    /// leaving the tip too near the nozzle's side, the hot nozzle on fresh material).
    fn fix_at(self, strut: Option<u32>, other: Option<u32>) -> &'static str {
        if self == IssueKind::NozzleCollision && other.is_some() && other == strut {
            "the nozzle presses on the strut it is laying, which leaves the tip too near the nozzle's side, more than the lean the tilt cone and the joints allowed: widen path.max_tilt_deg if the material allows, lengthen tool.free_tip to the part of the tip that sits in the node, or use a narrower tip"
        } else {
            self.fix()
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    Warning,
    Error,
}

impl Vocabulary for IssueKind {
    const ALL: &'static [Self] = &IssueKind::ALL;
    const WHAT: &'static str = "robot issue kind";
}

impl Vocabulary for Level {
    const ALL: &'static [Self] = &[Level::Warning, Level::Error];
    const WHAT: &'static str = "issue level";
}

/// One problem over a stretch of consecutive samples of one move.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Issue {
    pub kind: IssueKind,
    pub level: Level,
    /// The visit the move reaches, and the strut it prints (None for travels).
    pub visit: u32,
    pub strut: Option<u32>,
    /// The joint concerned (0-based: 0 is A1), where the kind is about one joint.
    pub joint: Option<u8>,
    /// The printed strut hit, for collisions.
    pub other_strut: Option<u32>,
    /// The sample with the worst margin, and the first and last sample of the stretch.
    pub sample: u32,
    pub first_sample: u32,
    pub last_sample: u32,
    /// The worst margin over the stretch (unit by kind, see [`IssueKind`]).
    pub margin: f64,
    pub fix: &'static str,
}

/// Totals of one kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KindSummary {
    pub kind: IssueKind,
    pub level: Level,
    pub records: usize,
    pub samples: usize,
    pub worst_margin: f64,
    pub worst_visit: u32,
    pub line: String,
}

/// Where a sample's finding belongs.
#[derive(Debug, Clone, Copy)]
pub struct At {
    pub sample: u32,
    pub motion: u32,
    pub visit: u32,
    pub strut: Option<u32>,
}

/// Collects findings sample by sample, merging each kind's consecutive samples of one move.
#[derive(Debug, Default)]
pub struct Collector {
    pub issues: Vec<Issue>,
    /// Per (kind, joint slot): the open record and the move it belongs to.
    open: Vec<Option<(usize, u32)>>,
}

const SLOTS: usize = 7;

impl Collector {
    pub fn new() -> Collector {
        Collector {
            issues: Vec::new(),
            open: vec![None; IssueKind::ALL.len() * SLOTS],
        }
    }

    /// Records a finding; a lower margin is worse.
    pub fn report(
        &mut self,
        kind: IssueKind,
        level: Level,
        joint: Option<u8>,
        margin: f64,
        other: Option<u32>,
        at: At,
    ) {
        let slot = kind as usize * SLOTS + joint.map_or(6, usize::from);
        if let Some((i, m)) = self.open[slot] {
            let issue = &mut self.issues[i];
            if m == at.motion && issue.last_sample + 1 == at.sample {
                issue.last_sample = at.sample;
                issue.level = issue.level.max(level);
                if margin < issue.margin {
                    issue.margin = margin;
                    issue.sample = at.sample;
                    issue.visit = at.visit;
                    issue.strut = at.strut;
                    issue.other_strut = other;
                    issue.fix = kind.fix_at(at.strut, other);
                }
                return;
            }
        }
        self.open[slot] = Some((self.issues.len(), at.motion));
        self.issues.push(Issue {
            kind,
            level,
            visit: at.visit,
            strut: at.strut,
            joint,
            other_strut: other,
            sample: at.sample,
            first_sample: at.sample,
            last_sample: at.sample,
            margin,
            fix: kind.fix_at(at.strut, other),
        });
    }

    /// One summary per kind found.
    pub fn summary(&self) -> Vec<KindSummary> {
        let mut out = Vec::new();
        for kind in IssueKind::ALL {
            let of: Vec<&Issue> = self.issues.iter().filter(|i| i.kind == kind).collect();
            let Some(worst) = of.iter().min_by(|a, b| a.margin.total_cmp(&b.margin)) else {
                continue;
            };
            let samples = of.iter().map(|i| (i.last_sample - i.first_sample + 1) as usize).sum();
            let level = of.iter().map(|i| i.level).max().unwrap_or(Level::Warning);
            let joint = worst.joint.map(|j| format!(" (A{})", j + 1)).unwrap_or_default();
            out.push(KindSummary {
                kind,
                level,
                records: of.len(),
                samples,
                worst_margin: worst.margin,
                worst_visit: worst.visit,
                line: format!(
                    "{:?} {}: {} stretches, {} samples, worst margin {:.3}{} at visit {} (sample {})",
                    level,
                    serde_json::to_value(kind)
                        .ok()
                        .and_then(|v| v.as_str().map(str::to_owned))
                        .unwrap_or_default(),
                    of.len(),
                    samples,
                    worst.margin,
                    joint,
                    worst.visit,
                    worst.sample
                ),
            });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(sample: u32, motion: u32) -> At {
        At {
            sample,
            motion,
            visit: motion + 1,
            strut: Some(motion),
        }
    }

    #[test]
    fn stretches_merge_within_a_move_and_every_one_is_kept() {
        let mut c = Collector::new();
        for s in 0..5 {
            c.report(
                IssueKind::WristSingularity,
                Level::Warning,
                None,
                4.0 - s as f64 * 0.5,
                None,
                at(s, 0),
            );
        }
        // A gap, then the same kind again; another move; another joint of another kind.
        c.report(IssueKind::WristSingularity, Level::Warning, None, 4.5, None, at(7, 0));
        c.report(IssueKind::WristSingularity, Level::Warning, None, 4.5, None, at(8, 1));
        c.report(IssueKind::NearJointLimit, Level::Warning, Some(5), 3.0, None, at(8, 1));
        c.report(IssueKind::NearJointLimit, Level::Warning, Some(3), 2.0, None, at(8, 1));
        assert_eq!(c.issues.len(), 5);
        let first = &c.issues[0];
        assert_eq!(
            (first.first_sample, first.last_sample, first.sample, first.margin),
            (0, 4, 4, 2.0)
        );
        let s = c.summary();
        assert_eq!(s.len(), 2);
        assert!(
            s[0].line.contains("(A4)") && s[0].line.contains("near_joint_limit"),
            "{}",
            s[0].line
        );
        assert_eq!(
            (s[1].kind, s[1].records, s[1].samples, s[1].worst_margin),
            (IssueKind::WristSingularity, 3, 7, 2.0)
        );
        let json = serde_json::to_value(&c.issues[3]).unwrap();
        assert_eq!(json["kind"], "near_joint_limit");
        assert_eq!(json["level"], "warning");
    }

    #[test]
    fn a_nozzle_on_the_strut_it_lays_is_told_apart_from_one_on_a_printed_strut() {
        let mut c = Collector::new();
        // Move 0 lays strut 0: first against strut 3 printed before, then deeper against itself.
        c.report(IssueKind::NozzleCollision, Level::Error, None, -0.2, Some(3), at(0, 0));
        assert!(c.issues[0].fix.contains("printed before"), "{}", c.issues[0].fix);
        c.report(IssueKind::NozzleCollision, Level::Error, None, -0.6, Some(0), at(1, 0));
        assert!(c.issues[0].fix.contains("it is laying"), "{}", c.issues[0].fix);
        // Move 1 lays strut 1 and touches strut 0 only.
        c.report(IssueKind::NozzleCollision, Level::Error, None, -0.4, Some(0), at(2, 1));
        assert!(c.issues[1].fix.contains("printed before"), "{}", c.issues[1].fix);
    }
}
