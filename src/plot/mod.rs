//! Drawing: line plots and tissue snapshots as SVG, and tissue movies as animated GIF
//! (plotters). Plots read recorded data only; nothing here simulates. Text is laid out
//! (and, in a GIF, drawn) with DejaVu Sans, compiled in (`DejaVuSans.ttf`, its licence
//! beside it), so every machine measures and draws labels alike.

use crate::error::{Error, Result};
use crate::tissue::{cell_shape, PeriodicBox, Tissue, Vec2};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
pub use plotters::style::RGBColor;
use std::path::Path;

/// DejaVu Sans (Bitstream Vera licence: `DejaVuSans-LICENSE.txt`).
const FONT: &[u8] = include_bytes!("DejaVuSans.ttf");

/// Registers [`FONT`] as plotters' "sans-serif", once per process.
fn register_font() {
    static DONE: std::sync::Once = std::sync::Once::new();
    DONE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("the compiled-in DejaVu Sans is a valid font"));
    });
}

/// An SVG drawing of `size` pixels, to be written to `path`.
fn svg(path: &Path, size: (u32, u32)) -> SVGBackend<'_> {
    register_font();
    SVGBackend::new(path, size)
}

/// Extensile cells (the ζ_e population), as in the paper: blue.
pub const EXTENSILE_BLUE: RGBColor = RGBColor(52, 120, 198);
/// Contractile cells (the ζ_c population): orange.
pub const CONTRACTILE_ORANGE: RGBColor = RGBColor(243, 142, 36);

/// Marks on snapshots (polar forces, a junction pointed at): red.
pub const MARK_RED: RGBColor = RGBColor(214, 39, 40);

/// Force arrows other than polar ones (e.g. the contractile force): blue.
pub const FORCE_BLUE: RGBColor = RGBColor(31, 119, 180);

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
#[derive(Debug, Clone, Default)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Half-lengths of vertical error bars, one per point (empty: none).
    pub errors: Vec<f64>,
    /// Drawn thin and pale, without markers or a legend entry (e.g. single replicates
    /// behind their mean); takes the colour of the next full series.
    pub faint: bool,
    /// Per point: its marker drawn open (e.g. where motion arrested). Empty: all filled.
    pub hollow: Vec<bool>,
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
    /// Dashed vertical lines (e.g. a threshold on the x axis).
    pub dashed_x: Vec<f64>,
    /// Fixed y range, or None to fit the data.
    pub y_range: Option<(f64, f64)>,
    /// Both axes logarithmic (points with x ≤ 0 or y ≤ 0 are left out).
    pub log_axes: bool,
    /// Where the legend goes: the corner the curves leave free.
    pub legend: Legend,
}

/// A corner of a plot, for its legend.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Legend {
    #[default]
    UpperRight,
    /// E.g. for curves rising from the lower left (an MSD on log–log axes).
    UpperLeft,
    /// E.g. for curves that all start high and some fall (a cluster breaking up).
    LowerLeft,
}

/// A tick label of a logarithmic axis at log₁₀ value `v` (a tick of [`log_ticks`]): the
/// value itself, e.g. 0.01, 0.5, 20, 1000.
fn log_tick(v: f64) -> String {
    let x = 10f64.powf(v);
    let digits = (-(x.log10().floor() as i32)).max(0) as usize;
    format!("{x:.digits$}")
}

/// The ticks of a logarithmic axis over log₁₀ values [a, b]: the decades inside it,
/// and 2 and 5 times each decade too when fewer than three decades fall inside.
fn log_ticks(a: f64, b: f64) -> Vec<f64> {
    let decades: Vec<f64> = (a.ceil() as i32..=b.floor() as i32).map(f64::from).collect();
    if decades.len() >= 3 {
        return decades;
    }
    let steps = [1.0f64, 2.0, 5.0].map(f64::log10);
    (a.floor() as i32..=b.ceil() as i32)
        .flat_map(|k| steps.map(|s| f64::from(k) + s))
        .filter(|v| (a..=b).contains(v))
        .collect()
}

/// The plot with every point, error bar and range in log₁₀ (for log–log axes).
fn to_log(plot: &LinePlot) -> LinePlot {
    let series = plot
        .series
        .iter()
        .map(|s| {
            let (points, errors): (Vec<(f64, f64)>, Vec<f64>) = s
                .points
                .iter()
                .enumerate()
                .filter(|(_, p)| p.0 > 0.0 && p.1 > 0.0)
                .map(|(i, &(x, y))| {
                    // A symmetric bar in log space: the larger of the two half-lengths.
                    let e = s.errors.get(i).map_or(f64::NAN, |&e| {
                        let up = (y + e).log10() - y.log10();
                        let down = if y > e { y.log10() - (y - e).log10() } else { up };
                        up.max(down)
                    });
                    ((x.log10(), y.log10()), e)
                })
                .unzip();
            Series {
                points,
                errors: if s.errors.is_empty() { Vec::new() } else { errors },
                ..s.clone()
            }
        })
        .collect();
    LinePlot {
        series,
        dotted_y: plot.dotted_y.iter().filter(|&&y| y > 0.0).map(|y| y.log10()).collect(),
        dashed_x: plot.dashed_x.iter().filter(|&&x| x > 0.0).map(|x| x.log10()).collect(),
        y_range: plot.y_range.map(|(a, b)| (a.log10(), b.log10())),
        ..plot.clone()
    }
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
    line_plots(path, std::slice::from_ref(plot))
}

/// Draws line plots side by side into one SVG file.
pub fn line_plots(path: &Path, plots: &[LinePlot]) -> Result<()> {
    let root = svg(path, (720 * plots.len() as u32, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    for (area, plot) in root.split_evenly((1, plots.len())).iter().zip(plots) {
        draw_line_plot(area, plot).map_err(|e| plot_error(path, e))?;
    }
    root.present().map_err(|e| plot_error(path, e))
}

fn draw_line_plot<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    plot: &LinePlot,
) -> std::result::Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let log = plot.log_axes;
    let logged;
    let plot = if log {
        logged = to_log(plot);
        &logged
    } else {
        plot
    };
    let xs = plot
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .chain(plot.dashed_x.iter().copied());
    let (x0, x1) = range_of(xs);
    let (y0, y1) = plot.y_range.unwrap_or_else(|| {
        range_of(
            plot.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .chain(plot.dotted_y.iter().copied()),
        )
    });
    let mut chart = ChartBuilder::on(root)
        .caption(&plot.title, ("sans-serif", 20))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    let label = |v: &f64| tick(*v);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(plot.x_label.as_str())
        .y_desc(plot.y_label.as_str())
        .axis_desc_style(("sans-serif", 18))
        .x_label_formatter(&label)
        .y_label_formatter(&label)
        .light_line_style(WHITE.mix(0.0));
    if log {
        // Decades (and 2, 5 within a short range), drawn below, not plotters' linear
        // steps in log space.
        mesh.x_labels(0).y_labels(0).disable_mesh();
    }
    mesh.draw().map_err(|e| err(&e))?;
    if log {
        draw_log_ticks(root, &chart, (x0, x1), (y0, y1)).map_err(|e| err(&e))?;
    }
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
    for &x in &plot.dashed_x {
        chart
            .draw_series(DashedLineSeries::new(
                vec![(x, y0), (x, y1)],
                8,
                5,
                BLACK.stroke_width(2),
            ))
            .map_err(|e| err(&e))?;
    }
    let mut colour_index = 0;
    for s in &plot.series {
        let color = PALETTE[colour_index % PALETTE.len()];
        let finite: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        if s.faint {
            chart
                .draw_series(LineSeries::new(finite, color.mix(0.35).stroke_width(1)))
                .map_err(|e| err(&e))?;
            continue;
        }
        colour_index += 1;
        let drawn = chart
            .draw_series(LineSeries::new(finite.clone(), color.stroke_width(2)))
            .map_err(|e| err(&e))?;
        if !s.label.is_empty() {
            drawn
                .label(s.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        if finite.len() <= 60 {
            let (open, filled): (Vec<_>, Vec<_>) = s
                .points
                .iter()
                .enumerate()
                .filter(|(_, p)| p.0.is_finite() && p.1.is_finite())
                .partition(|(k, _)| s.hollow.get(*k).copied().unwrap_or(false));
            chart
                .draw_series(filled.iter().map(|&(_, &p)| Circle::new(p, 3, color.filled())))
                .map_err(|e| err(&e))?;
            chart
                .draw_series(open.iter().flat_map(|&(_, &p)| {
                    [
                        Circle::new(p, 5, WHITE.filled()),
                        Circle::new(p, 5, color.stroke_width(2)),
                    ]
                }))
                .map_err(|e| err(&e))?;
        }
        let bars = s
            .points
            .iter()
            .zip(&s.errors)
            .filter(|((x, y), e)| x.is_finite() && y.is_finite() && e.is_finite())
            .map(|(&(x, y), &e)| ErrorBar::new_vertical(x, y - e, y, y + e, color.stroke_width(1), 6));
        chart.draw_series(bars).map_err(|e| err(&e))?;
    }
    if plot.series.iter().any(|s| !s.faint && !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(match plot.legend {
                Legend::UpperRight => SeriesLabelPosition::UpperRight,
                Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
                Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            })
            .draw()
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

/// The grid lines and labels of log–log axes at [`log_ticks`] (values in log₁₀).
fn draw_log_ticks<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (bx, by) = root.get_base_pixel();
    let at = |p: (f64, f64)| {
        let (px, py) = chart.backend_coord(&p);
        (px - bx, py - by)
    };
    let grid = BLACK.mix(0.2);
    let font = ("sans-serif", 12).into_font();
    for x in log_ticks(x0, x1) {
        root.draw(&PathElement::new(vec![at((x, y0)), at((x, y1))], grid))?;
        let (px, py) = at((x, y0));
        root.draw(&PathElement::new(vec![(px, py), (px, py + 5)], BLACK))?;
        let style = font.clone().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw(&Text::new(log_tick(x), (px, py + 8), style))?;
    }
    for y in log_ticks(y0, y1) {
        root.draw(&PathElement::new(vec![at((x0, y)), at((x1, y))], grid))?;
        let (px, py) = at((x0, y));
        root.draw(&PathElement::new(vec![(px - 5, py), (px, py)], BLACK))?;
        let style = font.clone().color(&BLACK).pos(Pos::new(HPos::Right, VPos::Center));
        root.draw(&Text::new(log_tick(y), (px - 8, py), style))?;
    }
    Ok(())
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

/// Passive cells: grey.
pub const PASSIVE_GREY: RGBColor = RGBColor(165, 165, 165);

/// Colour of a cell by the sign of its activity ζ: extensile blue, contractile orange,
/// passive grey (so a bulk or a cluster of either sign reads alike in every figure).
fn activity_colour(zeta: f64) -> RGBColor {
    if zeta > 0.0 {
        EXTENSILE_BLUE
    } else if zeta < 0.0 {
        CONTRACTILE_ORANGE
    } else {
        PASSIVE_GREY
    }
}

/// An arrow drawn on a snapshot, in the tissue's coordinates.
#[derive(Debug, Clone, Copy)]
pub struct Arrow {
    pub from: Vec2,
    /// Tip minus tail.
    pub vector: Vec2,
    pub colour: RGBColor,
}

/// One panel of a snapshot figure: a tissue, its title, which cells stand out, arrows.
#[derive(Debug, Clone)]
pub struct Snapshot<'a> {
    pub tissue: &'a Tissue,
    pub title: String,
    /// The cells drawn in full colour; every other cell is drawn pale. None: all in full.
    pub highlight: Option<Vec<usize>>,
    /// Cell directors as white segments.
    pub directors: bool,
    pub arrows: Vec<Arrow>,
    /// Thick segments (e.g. a junction to point at), drawn over the cells.
    pub segments: Vec<(Vec2, Vec2, RGBColor)>,
    /// Text centred on a point (e.g. cell labels).
    pub labels: Vec<(Vec2, String)>,
}

impl<'a> Snapshot<'a> {
    /// Every cell in its activity's colour, with directors, no arrows.
    pub fn plain(tissue: &'a Tissue, title: impl Into<String>) -> Self {
        Snapshot {
            tissue,
            title: title.into(),
            highlight: None,
            directors: true,
            arrows: Vec::new(),
            segments: Vec::new(),
            labels: Vec::new(),
        }
    }
}

/// Draws the tissue: cells as filled polygons coloured by activity (drawn across the
/// periodic boundary), directors as white segments, and the box outline.
pub fn tissue_snapshot(path: &Path, tissue: &Tissue, title: &str) -> Result<()> {
    let b = tissue.periodic_box();
    let height = (780.0 * b.ly / b.lx + 70.0) as u32;
    let root = svg(path, (820, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    draw_snapshot(&root, &Snapshot::plain(tissue, title)).map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}

/// Draws tissue snapshots as the frames of an animated GIF, `delay_ms` apart, each
/// `width` pixels wide (the height follows the box of the first frame's tissue).
pub fn tissue_movie(path: &Path, frames: &[Snapshot], width: u32, delay_ms: u32) -> Result<()> {
    register_font();
    let Some(first) = frames.first() else {
        return Err(plot_error(path, "a movie needs at least one frame"));
    };
    let b = first.tissue.periodic_box();
    let height = ((width as f64 - 40.0) * b.ly / b.lx + 70.0) as u32;
    let root = BitMapBackend::gif(path, (width, height), delay_ms)
        .map_err(|e| plot_error(path, e))?
        .into_drawing_area();
    for frame in frames {
        root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
        draw_snapshot(&root, frame).map_err(|e| plot_error(path, e))?;
        root.present().map_err(|e| plot_error(path, e))?;
    }
    Ok(())
}

/// A colour mixed with white: `keep` of the colour.
fn pale(c: RGBColor, keep: f64) -> RGBColor {
    let mix = |v: u8| (255.0 - keep * (255.0 - v as f64)).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// The drawn head of an arrow, as a fraction of the arrow's length (at most 0.35 tissue units).
const ARROW_HEAD: f64 = 0.3;

fn draw_snapshot<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Snapshot,
) -> std::result::Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let tissue = panel.tissue;
    let b = tissue.periodic_box();
    let mut chart = ChartBuilder::on(root)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(20)
        .build_cartesian_2d(0.0..b.lx, 0.0..b.ly)
        .map_err(|e| err(&e))?;
    let mut full = vec![panel.highlight.is_none(); tissue.n_cells()];
    for &c in panel.highlight.iter().flatten() {
        full[c] = true;
    }
    // The nine periodic images' offsets.
    let shifts: Vec<Vec2> = [-1.0, 0.0, 1.0]
        .iter()
        .flat_map(|&sx| [-1.0, 0.0, 1.0].map(|sy| Vec2::new(sx * b.lx, sy * b.ly)))
        .collect();
    let segment = |chart: &mut ChartContext<DB, _>, a: Vec2, c: Vec2, style: ShapeStyle| {
        for &shift in &shifts {
            if let Some((p, q)) = clip_segment(a + shift, c + shift, &b) {
                chart
                    .draw_series(std::iter::once(PathElement::new(vec![(p.x, p.y), (q.x, q.y)], style)))
                    .map_err(|e| err(&e))?;
            }
        }
        Ok::<(), String>(())
    };
    let mut directors = Vec::new();
    for (cell, &in_full) in full.iter().enumerate() {
        let poly = tissue.cell_polygon(cell);
        let colour = activity_colour(tissue.activities()[cell]);
        let colour = if in_full { colour } else { pale(colour, 0.3) };
        for &shift in &shifts {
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
        if panel.directors {
            let centre: Vec2 = poly.iter().sum::<Vec2>() / poly.len() as f64;
            let phi = cell_shape(tissue, cell).director_angle();
            let half = DIRECTOR_HALF_LENGTH * Vec2::new(phi.cos(), phi.sin());
            directors.push((centre - half, centre + half));
        }
    }
    for (a, c) in directors {
        segment(&mut chart, a, c, WHITE.stroke_width(2))?;
    }
    for arrow in &panel.arrows {
        let (tail, tip) = (arrow.from, arrow.from + arrow.vector);
        let style = arrow.colour.stroke_width(2);
        segment(&mut chart, tail, tip, style)?;
        // The head: two barbs at ±25° from the shaft, back from the tip.
        let length = arrow.vector.norm();
        if length > 0.0 {
            let back = -arrow.vector / length * (ARROW_HEAD * length).min(0.35);
            for angle in [0.44f64, -0.44] {
                let (s, c) = angle.sin_cos();
                let barb = Vec2::new(c * back.x - s * back.y, s * back.x + c * back.y);
                segment(&mut chart, tip, tip + barb, style)?;
            }
        }
    }
    for &(a, c, colour) in &panel.segments {
        segment(&mut chart, a, c, colour.stroke_width(5))?;
    }
    let centred = ("sans-serif", 26)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    for (at, text) in &panel.labels {
        let at = b.wrap(*at);
        chart
            .draw_series(std::iter::once(Text::new(text.clone(), (at.x, at.y), centred.clone())))
            .map_err(|e| err(&e))?;
    }
    let outline = vec![(0.0, 0.0), (b.lx, 0.0), (b.lx, b.ly), (0.0, b.ly), (0.0, 0.0)];
    chart
        .draw_series(std::iter::once(PathElement::new(outline, BLACK.stroke_width(2))))
        .map_err(|e| err(&e))?;
    Ok(())
}

/// A heat map over a grid of two parameters, with a colour bar.
#[derive(Debug, Clone)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Column and row values (cell labels), in drawing order (left to right, bottom to top).
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    /// values[row][column]; NaN draws grey.
    pub values: Vec<Vec<f64>>,
    /// The colour scale's ends.
    pub range: (f64, f64),
    pub colour_label: String,
    /// Cells (column, row) ringed in black and joined by a line, in order.
    pub marks: Vec<(usize, usize)>,
    /// The marks' legend entry.
    pub marks_label: String,
}

/// Viridis (plotters' eight anchors, linearly interpolated) at f in [0, 1]; a value that
/// is not finite takes the colour of 0.
fn viridis(f: f64) -> RGBColor {
    use plotters::style::colors::colormaps::{ColorMap, ViridisRGB};
    let f = if f.is_finite() { f.clamp(0.0, 1.0) } else { 0.0 };
    ColorMap::<RGBColor, f64>::get_color(&ViridisRGB, f)
}

/// Draws a heat map into an SVG file: one square per grid cell, labelled by its
/// parameter values, a colour bar on the right.
pub fn heat_map(path: &Path, map: &HeatMap) -> Result<()> {
    let root = svg(path, HEAT_MAP_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    draw_heat_map(&root, map).map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}

/// A heat map's size in pixels.
const HEAT_MAP_SIZE: (u32, u32) = (820, 640);

fn draw_heat_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    map: &HeatMap,
) -> std::result::Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let (w, _) = root.dim_in_pixel();
    let (main, bar) = root.split_horizontally(w * 700 / 820);
    let (nx, ny) = (map.xs.len() as u32, map.ys.len() as u32);
    let mut chart = ChartBuilder::on(&main)
        .caption(&map.title, ("sans-serif", 18))
        .margin(16)
        .margin_bottom(30)
        .x_label_area_size(48)
        .y_label_area_size(60)
        // A range 0..n segments into n + 1 cells: the last index is n − 1.
        .build_cartesian_2d((0..nx - 1).into_segmented(), (0..ny - 1).into_segmented())
        .map_err(|e| err(&e))?;
    let label = |values: &[f64], v: &SegmentValue<u32>| match v {
        SegmentValue::CenterOf(i) => values.get(*i as usize).map_or(String::new(), |x| tick(*x)),
        _ => String::new(),
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(map.x_label.as_str())
        .y_desc(map.y_label.as_str())
        .axis_desc_style(("sans-serif", 18))
        .x_labels(nx as usize)
        .y_labels(ny as usize)
        .label_style(("sans-serif", 14))
        .x_label_formatter(&|v| label(&map.xs, v))
        .y_label_formatter(&|v| label(&map.ys, v))
        .draw()
        .map_err(|e| err(&e))?;
    let (lo, hi) = map.range;
    let fraction = |v: f64| (v - lo) / (hi - lo);
    let cells = map.values.iter().enumerate().flat_map(|(row, line)| {
        line.iter().enumerate().map(move |(col, &v)| {
            let colour = if v.is_finite() {
                viridis(fraction(v))
            } else {
                RGBColor(190, 190, 190)
            };
            Rectangle::new(
                [
                    (SegmentValue::Exact(col as u32), SegmentValue::Exact(row as u32)),
                    (SegmentValue::Exact(col as u32 + 1), SegmentValue::Exact(row as u32 + 1)),
                ],
                colour.filled(),
            )
        })
    });
    chart.draw_series(cells).map_err(|e| err(&e))?;
    let centre = |&(c, r): &(usize, usize)| (SegmentValue::CenterOf(c as u32), SegmentValue::CenterOf(r as u32));
    if map.marks.len() > 1 {
        chart
            .draw_series(std::iter::once(PathElement::new(
                map.marks.iter().map(centre).collect::<Vec<_>>(),
                BLACK.stroke_width(2),
            )))
            .map_err(|e| err(&e))?;
    }
    chart
        .draw_series(
            map.marks
                .iter()
                .map(|m| Circle::new(centre(m), 9, BLACK.stroke_width(3))),
        )
        .map_err(|e| err(&e))?;
    if !map.marks.is_empty() {
        // The marks' key, under the axis (a legend box would hide cells).
        let (_, h) = main.dim_in_pixel();
        main.draw(&Circle::new((24, h as i32 - 14), 6, BLACK.stroke_width(2)))
            .map_err(|e| err(&e))?;
        main.draw(&Text::new(
            map.marks_label.clone(),
            (36, h as i32 - 21),
            ("sans-serif", 14).into_font(),
        ))
        .map_err(|e| err(&e))?;
    }
    // The colour bar: 100 bands from lo to hi.
    let mut scale = ChartBuilder::on(&bar)
        .margin_top(50)
        .margin_bottom(64)
        .margin_right(8)
        .y_label_area_size(50)
        .caption(&map.colour_label, ("sans-serif", 15))
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| err(&e))?;
    scale
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&|y| tick(*y))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|e| err(&e))?;
    let step = (hi - lo) / 100.0;
    // Each band reaches into the next, which is drawn over it: abutting bands would
    // leave antialiased seams between them.
    scale
        .draw_series((0..100).map(|k| {
            let y = lo + k as f64 * step;
            Rectangle::new(
                [(0.0, y), (1.0, (y + 2.0 * step).min(hi))],
                viridis(k as f64 / 99.0).filled(),
            )
        }))
        .map_err(|e| err(&e))?;
    Ok(())
}

/// One panel of a composite figure.
#[derive(Debug, Clone)]
pub enum Panel<'a> {
    Tissue(Snapshot<'a>),
    Line(LinePlot),
    Heat(HeatMap),
}

/// The width of one panel of a composite figure, in pixels.
const PANEL_WIDTH: u32 = 640;

impl Panel<'_> {
    /// Its height at PANEL_WIDTH.
    fn height(&self) -> u32 {
        match self {
            Panel::Tissue(s) => {
                let b = s.tissue.periodic_box();
                ((PANEL_WIDTH as f64 - 40.0) * b.ly / b.lx + 70.0) as u32
            }
            Panel::Line(_) => 520,
            Panel::Heat(_) => PANEL_WIDTH * HEAT_MAP_SIZE.1 / HEAT_MAP_SIZE.0,
        }
    }
}

/// Draws rows of panels into one SVG file: each row
/// as tall as its tallest panel, each panel PANEL_WIDTH wide, rows left-aligned.
pub fn panels(path: &Path, rows: &[Vec<Panel>]) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| plot_error(path, e);
    let heights: Vec<u32> = rows
        .iter()
        .map(|r| r.iter().map(Panel::height).max().unwrap_or(0))
        .collect();
    let columns = rows.iter().map(Vec::len).max().unwrap_or(1).max(1) as u32;
    let root = svg(path, (PANEL_WIDTH * columns, heights.iter().sum::<u32>().max(1))).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut top = 0;
    for (row, &h) in rows.iter().zip(&heights) {
        for (k, panel) in row.iter().enumerate() {
            let x = PANEL_WIDTH * k as u32;
            let area = root.clone().shrink((x, top), (PANEL_WIDTH, h));
            match panel {
                Panel::Tissue(s) => draw_snapshot(&area, s),
                Panel::Line(p) => draw_line_plot(&area, p),
                Panel::Heat(m) => draw_heat_map(&area, m),
            }
            .map_err(|e| err(&e))?;
        }
        top += h;
    }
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
    fn viridis_runs_from_dark_violet_to_yellow_and_interpolates_between_anchors() {
        let rgb = |c: RGBColor| (c.0, c.1, c.2);
        assert_eq!(rgb(viridis(0.0)), (68, 1, 84));
        assert_eq!(rgb(viridis(1.0)), (254, 232, 37));
        // Halfway between the fourth and fifth anchors, (39, 127, 143) and (31, 162, 136).
        assert_eq!(rgb(viridis(3.5 / 7.0)), (35, 145, 140));
        // Outside [0, 1] clamped; not finite: the colour of 0.
        assert_eq!(rgb(viridis(2.0)), rgb(viridis(1.0)));
        assert_eq!(rgb(viridis(-1.0)), rgb(viridis(0.0)));
        assert_eq!(rgb(viridis(f64::NAN)), rgb(viridis(0.0)));
    }

    #[test]
    fn log_axes_take_logs_drop_non_positive_points_and_label_real_values() {
        let plot = LinePlot {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: vec![Series {
                points: vec![(0.0, 1.0), (10.0, 100.0), (1000.0, 0.5)],
                errors: vec![0.1, 10.0, 0.25],
                ..Series::default()
            }],
            dotted_y: vec![0.0, 10.0],
            dashed_x: Vec::new(),
            y_range: None,
            log_axes: true,
            legend: Legend::UpperLeft,
        };
        let logged = to_log(&plot);
        let s = &logged.series[0];
        assert_eq!(s.points, vec![(1.0, 2.0), (3.0, 0.5f64.log10())]);
        // 100 ± 10: the bar's longer side in log space is the lower one.
        assert!((s.errors[0] - (2.0 - 90f64.log10())).abs() < 1e-12);
        assert!((s.errors[1] - (0.5f64.log10() - 0.25f64.log10())).abs() < 1e-12);
        assert_eq!(logged.dotted_y, vec![1.0]);
        assert_eq!(log_tick(2.0), "100");
        assert_eq!(log_tick(2f64.log10()), "2");
        assert_eq!(log_tick(-2.0), "0.01");
        assert_eq!(log_tick(-2.0 + 5f64.log10()), "0.05");
        // Decades when three or more fall inside, else 1, 2 and 5 per decade.
        assert_eq!(log_ticks(-0.3, 3.2), vec![0.0, 1.0, 2.0, 3.0]);
        let labels: Vec<String> = log_ticks(0.5, 2.1).into_iter().map(log_tick).collect();
        assert_eq!(labels, ["5", "10", "20", "50", "100"]);
    }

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
