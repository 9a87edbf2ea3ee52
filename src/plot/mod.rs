//! Drawing: line plots and tissue snapshots as SVG (plotters). Plots read recorded data
//! only; nothing here simulates.

use crate::error::{Error, Result};
use crate::tissue::{cell_shape, PeriodicBox, Tissue, Vec2};
use plotters::prelude::*;
use std::path::Path;

/// Extensile cells (the ζ_e population), as in the paper: blue.
pub const EXTENSILE_BLUE: RGBColor = RGBColor(52, 120, 198);
/// Contractile cells (the ζ_c population): orange.
pub const CONTRACTILE_ORANGE: RGBColor = RGBColor(243, 142, 36);

/// Distinct series colours (matplotlib's tab10).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// One curve of a line plot.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// A line plot: curves with markers, optional dotted horizontal reference lines.
#[derive(Debug, Clone)]
pub struct LinePlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Dotted horizontal lines (e.g. SI = 0.5).
    pub dotted_y: Vec<f64>,
    /// Fixed y range, or None to fit the data.
    pub y_range: Option<(f64, f64)>,
}

fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::BadData {
        path: path.into(),
        message: format!("drawing failed: {e}"),
    }
}

fn range_of(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 };
    (lo - pad, hi + pad)
}

/// A tick label: shortest form, no "-0".
fn tick(v: f64) -> String {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 {
        "0".into()
    } else {
        format!("{r}")
    }
}

/// Draws a line plot into an SVG file.
pub fn line_plot(path: &Path, plot: &LinePlot) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| plot_error(path, e);
    let root = SVGBackend::new(path, (720, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let xs = plot.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let (x0, x1) = range_of(xs);
    let (y0, y1) = plot.y_range.unwrap_or_else(|| {
        range_of(
            plot.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .chain(plot.dotted_y.iter().copied()),
        )
    });
    let mut chart = ChartBuilder::on(&root)
        .caption(&plot.title, ("sans-serif", 20))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(plot.x_label.as_str())
        .y_desc(plot.y_label.as_str())
        .axis_desc_style(("sans-serif", 18))
        .x_label_formatter(&|x| tick(*x))
        .y_label_formatter(&|y| tick(*y))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(|e| err(&e))?;
    for &y in &plot.dotted_y {
        chart
            .draw_series(DashedLineSeries::new(
                vec![(x0, y), (x1, y)],
                2,
                5,
                BLACK.stroke_width(1),
            ))
            .map_err(|e| err(&e))?;
    }
    for (i, s) in plot.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let finite: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(finite.clone(), color.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        if finite.len() <= 60 {
            chart
                .draw_series(finite.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(|e| err(&e))?;
        }
    }
    if plot.series.len() > 1 || plot.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}

/// Clips a polygon to the rectangle [0, lx] × [0, ly] (Sutherland–Hodgman).
fn clip_to_box(poly: &[Vec2], b: &PeriodicBox) -> Vec<Vec2> {
    let mut out = poly.to_vec();
    // (axis, bound, keep-if-below)
    for (axis, bound, below) in [(0, 0.0, false), (0, b.lx, true), (1, 0.0, false), (1, b.ly, true)] {
        let inside = |p: &Vec2| if below { p[axis] <= bound } else { p[axis] >= bound };
        let input = std::mem::take(&mut out);
        for (i, cur) in input.iter().enumerate() {
            let prev = &input[(i + input.len() - 1) % input.len()];
            let cross = |p: &Vec2, q: &Vec2| {
                let t = (bound - p[axis]) / (q[axis] - p[axis]);
                p + t * (q - p)
            };
            match (inside(prev), inside(cur)) {
                (true, true) => out.push(*cur),
                (true, false) => out.push(cross(prev, cur)),
                (false, true) => {
                    out.push(cross(prev, cur));
                    out.push(*cur);
                }
                (false, false) => {}
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

/// Colour of a cell by its type id.
fn type_colour(kind: u8) -> RGBColor {
    match kind {
        0 => EXTENSILE_BLUE,
        1 => CONTRACTILE_ORANGE,
        _ => RGBColor(170, 170, 170),
    }
}

/// Draws the tissue: cells as filled polygons coloured by type (drawn across the
/// periodic boundary), directors as white segments, and the box outline.
pub fn tissue_snapshot(path: &Path, tissue: &Tissue, title: &str) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| plot_error(path, e);
    let b = tissue.periodic_box();
    let width = 820u32;
    let plot_w = width as f64 - 40.0;
    let height = (plot_w * b.ly / b.lx + 70.0) as u32;
    let root = SVGBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(20)
        .build_cartesian_2d(0.0..b.lx, 0.0..b.ly)
        .map_err(|e| err(&e))?;
    let shifts = [-1.0, 0.0, 1.0];
    let mut directors = Vec::new();
    for cell in 0..tissue.n_cells() {
        let poly = tissue.cell_polygon(cell);
        let colour = type_colour(tissue.cell_types()[cell].0);
        for sx in shifts {
            for sy in shifts {
                let shift = Vec2::new(sx * b.lx, sy * b.ly);
                let moved: Vec<Vec2> = poly.iter().map(|p| p + shift).collect();
                let clipped = clip_to_box(&moved, &b);
                if clipped.len() < 3 {
                    continue;
                }
                let pts: Vec<(f64, f64)> = clipped.iter().map(|p| (p.x, p.y)).collect();
                chart
                    .draw_series(std::iter::once(Polygon::new(pts.clone(), colour.filled())))
                    .map_err(|e| err(&e))?;
                let mut outline = pts;
                outline.push(outline[0]);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        outline,
                        RGBColor(40, 40, 40).stroke_width(1),
                    )))
                    .map_err(|e| err(&e))?;
            }
        }
        let centre: Vec2 = poly.iter().sum::<Vec2>() / poly.len() as f64;
        let phi = cell_shape(tissue, cell).director_angle();
        let half = DIRECTOR_HALF_LENGTH * Vec2::new(phi.cos(), phi.sin());
        directors.push((centre - half, centre + half));
    }
    for (a, c) in directors {
        for sx in shifts {
            for sy in shifts {
                let shift = Vec2::new(sx * b.lx, sy * b.ly);
                if let Some((p, q)) = clip_segment(a + shift, c + shift, &b) {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(p.x, p.y), (q.x, q.y)],
                            WHITE.stroke_width(2),
                        )))
                        .map_err(|e| err(&e))?;
                }
            }
        }
    }
    let outline = vec![(0.0, 0.0), (b.lx, 0.0), (b.lx, b.ly), (0.0, b.ly), (0.0, 0.0)];
    chart
        .draw_series(std::iter::once(PathElement::new(outline, BLACK.stroke_width(2))))
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// Half the drawn length of a director (cells have unit area).
const DIRECTOR_HALF_LENGTH: f64 = 0.3;

/// Clips a segment to the box (Liang–Barsky); None if it misses.
fn clip_segment(a: Vec2, c: Vec2, b: &PeriodicBox) -> Option<(Vec2, Vec2)> {
    let d = c - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-d.x, a.x), (d.x, b.lx - a.x), (-d.y, a.y), (d.y, b.ly - a.y)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then(|| (a + t0 * d, a + t1 * d))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_part_inside_the_box() {
        let b = PeriodicBox { lx: 2.0, ly: 2.0 };
        let square = [
            Vec2::new(-1.0, -1.0),
            Vec2::new(1.0, -1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(-1.0, 1.0),
        ];
        let c = clip_to_box(&square, &b);
        let area: f64 = (0..c.len())
            .map(|i| c[i].x * c[(i + 1) % c.len()].y - c[(i + 1) % c.len()].x * c[i].y)
            .sum::<f64>()
            / 2.0;
        assert!((area - 1.0).abs() < 1e-12, "{area}");
        assert!(
            clip_segment(Vec2::new(-1.0, 1.0), Vec2::new(3.0, 1.0), &b).is_some_and(|(p, q)| p.x == 0.0 && q.x == 2.0)
        );
        assert!(clip_segment(Vec2::new(-1.0, 3.0), Vec2::new(3.0, 3.0), &b).is_none());
    }
}
