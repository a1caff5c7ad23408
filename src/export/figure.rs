//! The figures of `wingbeat plot` (docs/formats.md#figures) as data: panels
//! of named series with axis labels and units, built from a session's
//! results, time histories, wing geometry and wake. [`super::figure_svg`]
//! draws them; nothing here draws or evaluates the model.
//!
//! | figure | panels | series |
//! | --- | --- | --- |
//! | `power-curve` | P against V (thesis Fig 36) | one line per group, V_mp and V_mc marks |
//! | `speed-kinematics` | f, Φ, Θ, γ, E, T_d against V (Fig 37) | one line per group |
//! | `envelopes` | the six variables against V (Fig 34) | 5 %, 3 %, 1 % bands, the global minimum |
//! | `histories` | φ, θ, e and P per wing against the phase (Fig 23a, 31e) | one line each |
//! | `wingbeat` | side, top and front views of the wing (Fig 30, 35) | postures, tip path, wrist path |
//! | `wake` | side and top views of the wake markers (Fig 28) | markers coloured by Γ |

use super::history::HistoryTable;
use super::ExportError;
use crate::model::geometry::{PathFrame, Point};
use crate::model::variables::Variable;
use crate::study::replay::{self, SolutionWing};
use crate::study::results::StudyResults;
use crate::study::summary::{characteristic_speeds, group_label, groups};
use crate::wake::Marker;

/// Which figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Plot {
    /// Mechanical power against flight speed, with V_mp and V_mc.
    PowerCurve,
    /// The optimal kinematic variables against flight speed.
    SpeedKinematics,
    /// The ranges of the variables within 1, 3 and 5 % of the optimum.
    Envelopes,
    /// Joint angles, extension and power over one solution's beat.
    Histories,
    /// Side, top and front views of one solution's wing postures and paths.
    Wingbeat,
    /// Side and top views of a wake case's markers, coloured by circulation.
    Wake,
}

impl Plot {
    /// Every figure, in the order of the table above.
    pub const ALL: [Plot; 6] = [
        Plot::PowerCurve,
        Plot::SpeedKinematics,
        Plot::Envelopes,
        Plot::Histories,
        Plot::Wingbeat,
        Plot::Wake,
    ];

    /// The name on the command line (`--what NAME`) and in file names.
    pub fn name(self) -> &'static str {
        match self {
            Plot::PowerCurve => "power-curve",
            Plot::SpeedKinematics => "speed-kinematics",
            Plot::Envelopes => "envelopes",
            Plot::Histories => "histories",
            Plot::Wingbeat => "wingbeat",
            Plot::Wake => "wake",
        }
    }

    /// Whether `--solution` names a solution (`POINT.RANK`) or a wake case.
    pub fn of_solution(self) -> bool {
        matches!(self, Plot::Histories | Plot::Wingbeat)
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum Style {
    /// Lines through the points, with a marker at each.
    Line,
    /// Polylines without markers (wing outlines, paths).
    Outline,
    /// A filled band between `lower` (the points' y) and these upper values.
    Band(Vec<f64>),
    /// Dots coloured by these values (a diverging map, symmetric about 0).
    Colored(Vec<f64>),
}

/// One named series: one or more polylines of `(x, y)` points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// How it is drawn.
    pub style: Style,
    /// Its polylines (one for most series; one per posture for outlines).
    pub parts: Vec<Vec<(f64, f64)>>,
}

/// A vertical mark on a panel (`V_mp = 11.3 m/s`).
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// Where (x).
    pub x: f64,
    /// Its label.
    pub label: String,
}

/// One chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Title above the chart.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Vertical marks.
    pub marks: Vec<Mark>,
    /// One metre is as long on both axes (views of the wing and wake).
    pub equal_axes: bool,
}

/// A figure: panels in a grid of `columns` columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title over the figure.
    pub title: String,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Columns of the grid.
    pub columns: usize,
}

fn panel(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.to_string(),
        x_label: x_label.to_string(),
        y_label: y_label.to_string(),
        series,
        marks: Vec::new(),
        equal_axes: false,
    }
}

fn line(name: String, points: Vec<(f64, f64)>) -> Series {
    Series {
        name,
        style: Style::Line,
        parts: vec![points],
    }
}

const SPEED: &str = "flight speed V (m/s)";

/// The groups of fixed-speed points: label and points, or an error naming
/// the figure when the study swept no speed.
fn speed_groups(
    results: &StudyResults,
    plot: Plot,
) -> Result<Vec<(String, Vec<&crate::study::results::PointResult>)>, ExportError> {
    let out: Vec<_> = groups(&results.points)
        .into_iter()
        .filter(|g| g.points.iter().any(|p| p.condition.speed_ms.is_some()))
        .map(|g| {
            let label = group_label(&g);
            (label, g.points)
        })
        .collect();
    if out.is_empty() {
        return Err(ExportError::Figure {
            figure: plot.name(),
            reason: format!(
                "study {} has no fixed-speed points (it needs a speed sweep)",
                results.study
            ),
        });
    }
    Ok(out)
}

/// `name`, or `name (group)` when there are several groups.
fn named(name: &str, group: &str, several: bool) -> String {
    if several && !group.is_empty() {
        format!("{name} ({group})")
    } else {
        name.to_string()
    }
}

/// Power against speed of every group, V_mp and V_mc marked (thesis Fig 36).
pub fn power_curve(results: &StudyResults) -> Result<Figure, ExportError> {
    let gs = speed_groups(results, Plot::PowerCurve)?;
    let several = gs.len() > 1;
    let mut p = panel("", SPEED, "mechanical power P (W)", Vec::new());
    for (label, points) in &gs {
        let speeds = characteristic_speeds(points);
        let suffix = if several {
            format!(" {label}")
        } else {
            String::new()
        };
        if let Some((v, _)) = speeds.vmp {
            p.marks.push(Mark {
                x: v,
                label: format!("V_mp{suffix} = {v:.2} m/s"),
            });
        }
        if let Some((v, _)) = speeds.vmc {
            p.marks.push(Mark {
                x: v,
                label: format!("V_mc{suffix} = {v:.2} m/s"),
            });
        }
        p.series
            .push(line(named("P", label, several), speeds.power));
    }
    Ok(Figure {
        title: format!("Power curve: {} ({})", results.study, results.bird),
        panels: vec![p],
        columns: 1,
    })
}

/// The value of `variable` in a stored solution.
fn value_of(results: &StudyResults, s: &crate::study::results::Solution, v: Variable) -> f64 {
    let (k, c) = replay::kinematics_of(s, results);
    v.get(&k, &c)
}

/// The six kinematic variables of the global minimum against speed (thesis Fig 37).
pub fn speed_kinematics(results: &StudyResults) -> Result<Figure, ExportError> {
    let gs = speed_groups(results, Plot::SpeedKinematics)?;
    let several = gs.len() > 1;
    let panels = Variable::WING
        .iter()
        .map(|&v| {
            let series = gs
                .iter()
                .map(|(label, points)| {
                    let pts = points
                        .iter()
                        .filter_map(|p| {
                            let g = p.global.as_ref()?;
                            Some((p.condition.speed_ms?, value_of(results, g, v)))
                        })
                        .collect();
                    line(named("global minimum", label, several), pts)
                })
                .collect();
            panel(v.description(), SPEED, v.label(), series)
        })
        .collect();
    Ok(Figure {
        title: format!("Optimal kinematics: {} ({})", results.study, results.bird),
        panels,
        columns: 2,
    })
}

/// The ranges of each variable over the minima within 1, 3 and 5 % of the
/// global minimum, as bands against speed, with the global minimum (thesis
/// Fig 34). The first group only, when the study has several.
pub fn envelopes(results: &StudyResults) -> Result<Figure, ExportError> {
    let gs = speed_groups(results, Plot::Envelopes)?;
    let (label, points) = &gs[0];
    let surpluses: Vec<f64> = {
        let mut s: Vec<f64> = points
            .iter()
            .flat_map(|p| p.envelopes.iter().map(|e| e.surplus_percent))
            .collect();
        s.sort_by(|a, b| b.total_cmp(a));
        s.dedup();
        s
    };
    let panels = Variable::WING
        .iter()
        .map(|&v| {
            let mut series: Vec<Series> = surpluses
                .iter()
                .map(|&surplus| {
                    let (lower, upper): (Vec<(f64, f64)>, Vec<f64>) = points
                        .iter()
                        .filter_map(|p| {
                            let e = p.envelopes.iter().find(|e| e.surplus_percent == surplus)?;
                            let [lo, hi] = *e.ranges.get(v.key())?;
                            Some(((p.condition.speed_ms?, lo), hi))
                        })
                        .unzip();
                    Series {
                        name: format!("within {surplus} %"),
                        style: Style::Band(upper),
                        parts: vec![lower],
                    }
                })
                .collect();
            let global = points
                .iter()
                .filter_map(|p| {
                    Some((
                        p.condition.speed_ms?,
                        value_of(results, p.global.as_ref()?, v),
                    ))
                })
                .collect();
            series.push(line("global minimum".into(), global));
            panel(v.description(), SPEED, v.label(), series)
        })
        .collect();
    let of = if label.is_empty() {
        String::new()
    } else {
        format!(", {label}")
    };
    Ok(Figure {
        title: format!("Envelopes: {} ({}{of})", results.study, results.bird),
        panels,
        columns: 2,
    })
}

/// φ, θ, e and the power of one wing over the beat of solution `id`.
pub fn histories(table: &HistoryTable, id: &str) -> Result<Figure, ExportError> {
    let phase = table.phase();
    let column = |name: &str| -> Result<Vec<(f64, f64)>, ExportError> {
        let values = table.column(name).ok_or_else(|| ExportError::Figure {
            figure: Plot::Histories.name(),
            reason: format!("the histories of {id} have no column {name}"),
        })?;
        Ok(phase.iter().copied().zip(values.iter().copied()).collect())
    };
    const PHASE: &str = "wingbeat phase t/T";
    let angles = vec![
        line("elevation φ".into(), column("elevation_deg")?),
        line("pronation θ".into(), column("pronation_deg")?),
    ];
    Ok(Figure {
        title: format!("Time histories of solution {id}"),
        panels: vec![
            panel("joint angles", PHASE, "angle (°)", angles),
            panel(
                "extension",
                PHASE,
                "extension e",
                vec![line(
                    "e (0 retracted, 1 extended)".into(),
                    column("extension")?,
                )],
            ),
            panel(
                "power",
                PHASE,
                "power per wing (W)",
                vec![line("P per wing".into(), column("power_per_wing_w")?)],
            ),
        ],
        columns: 1,
    })
}

/// Postures, tip and wrist paths of one wing in three views (body axes:
/// x0 forward, y0 spanwise, z0 up; thesis Fig 30, and the paths of Fig 35).
pub fn wingbeat(wing: &SolutionWing, postures: usize, path_instants: usize) -> Figure {
    let g = &wing.geometry;
    let k = &wing.kinematics;
    let outlines: Vec<Vec<Point>> = g
        .postures(k, postures, PathFrame::Body)
        .iter()
        .map(|p| p.outline())
        .collect();
    let samples = g.paths(k, path_instants, PathFrame::Body);
    let tip: Vec<Point> = samples.iter().map(|s| s.tip).collect();
    let wrist: Vec<Point> = samples.iter().map(|s| s.wrist).collect();
    let view = |title: &str, (a, b): (usize, usize), labels: (&str, &str)| {
        let project = |pts: &[Point]| pts.iter().map(|p| (p[a], p[b])).collect::<Vec<_>>();
        let mut p = panel(
            title,
            labels.0,
            labels.1,
            vec![
                Series {
                    name: format!("{postures} postures"),
                    style: Style::Outline,
                    parts: outlines.iter().map(|o| project(o)).collect(),
                },
                Series {
                    name: "tip path".into(),
                    style: Style::Outline,
                    parts: vec![project(&tip)],
                },
                Series {
                    name: "wrist path".into(),
                    style: Style::Outline,
                    parts: vec![project(&wrist)],
                },
            ],
        );
        p.equal_axes = true;
        p
    };
    let (x, y, z) = ("x0 forward (m)", "y0 spanwise (m)", "z0 up (m)");
    Figure {
        title: format!("Wingbeat of solution {} (body axes)", wing.id),
        panels: vec![
            view("side view", (0, 2), (x, z)),
            view("top view", (0, 1), (x, y)),
            view("front view", (1, 2), (y, z)),
        ],
        columns: 1,
    }
}

/// The wake's markers in side and top view, coloured by their circulation
/// Γ (m²/s; thesis Fig 28).
pub fn wake(markers: &[Marker], title: &str) -> Figure {
    let gamma: Vec<f64> = markers.iter().map(|m| m.circulation_m2_s).collect();
    let view = |name: &str, (a, b): (usize, usize), labels: (&str, &str)| {
        let mut p = panel(
            name,
            labels.0,
            labels.1,
            vec![Series {
                name: "markers, circulation Γ (m²/s)".into(),
                style: Style::Colored(gamma.clone()),
                parts: vec![markers
                    .iter()
                    .map(|m| (m.position[a], m.position[b]))
                    .collect()],
            }],
        );
        p.equal_axes = true;
        p
    };
    let x = "x0 forward (m)";
    Figure {
        title: title.to_string(),
        panels: vec![
            view("side view", (0, 2), (x, "z0 up (m)")),
            view("top view", (0, 1), (x, "y0 spanwise (m)")),
        ],
        columns: 1,
    }
}
