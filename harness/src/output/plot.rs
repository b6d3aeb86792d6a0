//! SVG plots (plotters' SVG backend; text is written as SVG `<text>`, so no
//! font files are needed).

use crate::error::HarnessError;
use plotters::prelude::*;

const SIZE: (u32, u32) = (960, 560);

fn err<E: std::fmt::Debug>(e: E) -> HarnessError {
    HarnessError::runtime(format!("plotting failed: {e:?}"))
}

fn colour(k: usize) -> RGBColor {
    const C: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(23, 190, 207),
    ];
    C[k % C.len()]
}

type Root<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// Draws one SVG figure of [`SIZE`] on white and returns its text.
fn svg(draw: impl FnOnce(&Root<'_>) -> Result<(), HarnessError>) -> Result<String, HarnessError> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        draw(&root)?;
        root.present().map_err(err)?;
    }
    Ok(buf)
}

/// The frame every figure shares: caption, margin and axis label areas.
fn frame<'a, 'b>(
    root: &'a Root<'b>,
    title: &str,
    font: u32,
) -> ChartBuilder<'a, 'static, SVGBackend<'b>> {
    let mut b = ChartBuilder::on(root);
    b.caption(title, ("sans-serif", font))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(72);
    b
}

/// The legend box every figure shares.
fn legend<'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, CT>,
    at: SeriesLabelPosition,
) -> Result<(), HarnessError> {
    chart
        .configure_series_labels()
        .position(at)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)
}

/// A line of colour `c`, `width` px wide, through `pts`, named `label` in
/// the legend (a 2 px stroke there).
fn line<'a, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, CT>,
    pts: impl IntoIterator<Item = (f64, f64)>,
    c: RGBColor,
    width: u32,
    label: impl Into<String>,
) -> Result<(), HarnessError> {
    chart
        .draw_series(LineSeries::new(pts, c.stroke_width(width)))
        .map_err(err)?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    Ok(())
}

/// Filled circles of colour `c` and `radius` px at `pts`, named `label` in
/// the legend.
fn circles<'a, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, CT>,
    pts: &[(f64, f64)],
    c: RGBColor,
    radius: i32,
    label: impl Into<String>,
) -> Result<(), HarnessError> {
    chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, radius, c.filled())))
        .map_err(err)?
        .label(label)
        .legend(move |(x, y)| Circle::new((x + 10, y), radius, c.filled()));
    Ok(())
}

fn span(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi > lo {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        (lo - 1.0, lo + 1.0)
    }
}

/// Pressure history of each gauge: `series` of (label, values at `times`).
pub fn pressure_history(
    title: &str,
    times: &[f64],
    series: &[(String, Vec<f64>)],
) -> Result<String, HarnessError> {
    svg(|root| {
        let t1 = times.last().copied().unwrap_or(1.0).max(1e-9);
        let pmax = series
            .iter()
            .flat_map(|(_, v)| v.iter().copied())
            .filter(|v| v.is_finite())
            .fold(0.0f64, f64::max);
        let pmin = series
            .iter()
            .flat_map(|(_, v)| v.iter().copied())
            .filter(|v| v.is_finite())
            .fold(0.0f64, f64::min);
        let (y0, y1) = span(pmin, if pmax > pmin { pmax } else { pmin + 1.0 });
        let mut chart = frame(root, title, 22)
            .build_cartesian_2d(0.0..t1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc("pressure (Pa)")
            .draw()
            .map_err(err)?;
        for (k, (label, v)) in series.iter().enumerate() {
            let pts = times.iter().copied().zip(v.iter().copied());
            line(&mut chart, pts, colour(k), 1, label)?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)
    })
}

/// The points a logarithmic Cp axis can draw (finite, positive).
fn drawable(pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    pts.iter()
        .copied()
        .filter(|p| p.1 > 0.0 && p.1.is_finite())
        .collect()
}

/// Cp against the incident angle: the MPS points (overall and per gauge),
/// the like-for-like reference of each gauge (a line in the gauge's
/// colour) and, for scale, Wagner's point peak of a symmetric wedge, on a
/// logarithmic Cp axis.
pub fn cp_vs_angle(
    overall: &[(f64, f64)],
    per_gauge: &[(String, Vec<(f64, f64)>)],
    references: &[(String, Vec<(f64, f64)>)],
    wagner: impl Fn(f64) -> f64,
) -> Result<String, HarnessError> {
    svg(|root| {
        let amax = overall.iter().map(|p| p.0).fold(1.0f64, f64::max).max(10.0);
        let all = overall
            .iter()
            .chain(per_gauge.iter().flat_map(|(_, v)| v.iter()))
            .chain(references.iter().flat_map(|(_, v)| v.iter()))
            .map(|p| p.1);
        let lo = all
            .clone()
            .filter(|v| v.is_finite() && *v > 0.0)
            .fold(f64::INFINITY, f64::min)
            .min(10.0);
        let hi = all
            .filter(|v| v.is_finite())
            .fold(0.0f64, f64::max)
            .max(wagner(1.0).min(1e5));
        let y0 = if lo.is_finite() {
            10f64.powf(lo.log10().floor())
        } else {
            1.0
        };
        let y1 = 10f64.powf(hi.log10().ceil());
        let mut chart = frame(root, "Cp against incident angle: MPS and the one-sided Wagner plate read by the same transducer", 20)
            .build_cartesian_2d(-0.25..amax + 0.25, (y0..y1).log_scale())
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("incident angle alpha (deg)")
            .y_desc("Cp = P_max / (0.5 rho U^2)")
            .draw()
            .map_err(err)?;
        // Wagner: infinite at 0, drawn from the first angle where it fits.
        let mut curve = Vec::new();
        let steps = 400;
        for k in 1..=steps {
            let a = amax * k as f64 / steps as f64;
            let c = wagner(a);
            if c.is_finite() && c <= y1 {
                curve.push((a, c));
            }
        }
        let black = RGBColor(60, 60, 60);
        let wagner = "Wagner (1932), point peak of a symmetric wedge (not comparable): 1 + pi^2/(4 tan^2 alpha)";
        line(&mut chart, curve, black, 2, wagner)?;
        for (k, (label, pts)) in references.iter().enumerate() {
            line(&mut chart, drawable(pts), colour(k + 1), 2, label)?;
        }
        for (k, (label, pts)) in per_gauge.iter().enumerate() {
            circles(&mut chart, &drawable(pts), colour(k + 1), 3, label)?;
        }
        let c = colour(0);
        let pts = drawable(overall);
        chart
            .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
            .map_err(err)?;
        circles(&mut chart, &pts, c, 5, "MPS, max over the gauges")?;
        legend(&mut chart, SeriesLabelPosition::UpperRight)
    })
}

/// Impact peak pressure against block density with the least-squares line
/// `a + b rho`.
pub fn peak_vs_density(
    points: &[(f64, f64)],
    fit: Option<(f64, f64)>,
) -> Result<String, HarnessError> {
    svg(|root| {
        let xmax = points.iter().map(|p| p.0).fold(0.0f64, f64::max) * 1.1 + 1.0;
        let ymax = points
            .iter()
            .map(|p| p.1)
            .filter(|v| v.is_finite())
            .fold(0.0f64, f64::max)
            * 1.15
            + 1.0;
        let mut chart = frame(
            root,
            "Impact pressure at the block's bottom centre against density",
            22,
        )
        .build_cartesian_2d(0.0..xmax, 0.0..ymax)
        .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("block density (kg/m^3)")
            .y_desc("impact peak pressure (Pa)")
            .draw()
            .map_err(err)?;
        if let Some((a, b)) = fit {
            let label = format!("least squares: {a:.0} Pa + {b:.3} Pa/(kg/m^3) x rho");
            let ends = [(0.0, a), (xmax, a + b * xmax)];
            line(&mut chart, ends, colour(1), 2, label)?;
        }
        circles(&mut chart, points, colour(0), 5, "MPS")?;
        legend(&mut chart, SeriesLabelPosition::UpperLeft)
    })
}

/// How an [`xy_plot`] series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A line through the points.
    Line,
    /// Filled circles.
    Points,
    /// A dashed-looking thin line (drawn as small dots).
    Dots,
}

/// A general x-y plot: `series` of (label, style, points), linear axes
/// spanning every finite point (and the origin when `from_zero`).
pub fn xy_plot(
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Style, Vec<(f64, f64)>)],
    from_zero: bool,
) -> Result<String, HarnessError> {
    svg(|root| {
        let pts = || {
            series
                .iter()
                .flat_map(|(_, _, v)| v.iter().copied())
                .filter(|p| p.0.is_finite() && p.1.is_finite())
        };
        let z = if from_zero { 0.0 } else { f64::INFINITY };
        let (x0, x1) = span(
            pts().map(|p| p.0).fold(z, f64::min),
            pts().map(|p| p.0).fold(-z, f64::max),
        );
        let (y0, y1) = span(
            pts().map(|p| p.1).fold(z, f64::min),
            pts().map(|p| p.1).fold(-z, f64::max),
        );
        let mut chart = frame(root, title, 20)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(y_desc)
            .draw()
            .map_err(err)?;
        for (k, (label, style, v)) in series.iter().enumerate() {
            let c = colour(k);
            let v: Vec<(f64, f64)> = v
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            match style {
                Style::Line => line(&mut chart, v, c, 2, label)?,
                Style::Points => circles(&mut chart, &v, c, 5, label)?,
                Style::Dots => circles(&mut chart, &v, c, 2, label)?,
            }
        }
        legend(&mut chart, SeriesLabelPosition::UpperLeft)
    })
}
