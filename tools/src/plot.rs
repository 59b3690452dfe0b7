//! `ashlar bench --plot out.svg`: one horizontal bar a technique, its GPU frame time (median
//! over runs) stacked from its passes' medians, a whisker to the frame's p95 (plotters' SVG
//! backend; text is left to the SVG viewer's fonts, so no font library is needed).
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One technique's bar.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotRow {
    pub name: String,
    /// GPU frame time, ms: median and 95th percentile.
    pub median: f64,
    pub p95: f64,
    /// Each pass's median, ms, in submission order.
    pub passes: Vec<(String, f64)>,
}

/// Colours of the passes, by name, in order of first appearance (cycled).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0x4e, 0x79, 0xa7),
    RGBColor(0xf2, 0x8e, 0x2b),
    RGBColor(0x59, 0xa1, 0x4f),
    RGBColor(0xe1, 0x57, 0x59),
    RGBColor(0x76, 0xb7, 0xb2),
    RGBColor(0xed, 0xc9, 0x48),
    RGBColor(0xb0, 0x7a, 0xa1),
    RGBColor(0x9c, 0x75, 0x5f),
];

/// The chart as SVG text; `title` heads it (device, size, runs).
pub fn bench_svg(rows: &[PlotRow], title: &str) -> Result<String, String> {
    if rows.is_empty() {
        return Err("nothing to plot".into());
    }
    let mut names: Vec<&str> = Vec::new();
    for r in rows {
        for (p, _) in &r.passes {
            if !names.contains(&p.as_str()) {
                names.push(p);
            }
        }
    }
    let colour = |pass: &str| {
        let i = names.iter().position(|n| *n == pass).unwrap_or(0);
        PALETTE[i % PALETTE.len()]
    };
    let finite = |x: f64| if x.is_finite() { x.max(0.0) } else { 0.0 };
    let top = rows
        .iter()
        .map(|r| {
            finite(r.p95)
                .max(finite(r.median))
                .max(r.passes.iter().map(|p| finite(p.1)).sum())
        })
        .fold(0.0, f64::max);
    let x_max = if top > 0.0 { top * 1.1 } else { 1.0 };
    let n = rows.len();
    // Room under the bars for the legend (one 16 px line a pass name, bars 26 px apart).
    let extra = (names.len() as f64 * 16.0 + 12.0) / 26.0;
    let height = 110 + (26.0 * (n as f64 + extra)) as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, height)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(32)
            .y_label_area_size(140)
            .build_cartesian_2d(0.0..x_max, -extra..n as f64)
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(0)
            .x_desc("GPU frame time, ms (bars: passes' medians; whisker: frame p95)")
            .draw()
            .map_err(e)?;
        for (k, r) in rows.iter().enumerate() {
            let y0 = (n - 1 - k) as f64 + 0.2;
            let y1 = y0 + 0.6;
            let mut x = 0.0;
            for (p, ms) in &r.passes {
                let w = finite(*ms);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x, y0), (x + w, y1)],
                        colour(p).filled(),
                    )))
                    .map_err(e)?;
                x += w;
            }
            let (m, p95) = (finite(r.median), finite(r.p95));
            let yc = (y0 + y1) / 2.0;
            chart
                .draw_series([
                    PathElement::new(vec![(m, yc), (p95.max(m), yc)], BLACK.stroke_width(2)),
                    PathElement::new(
                        vec![(p95.max(m), y0 + 0.1), (p95.max(m), y1 - 0.1)],
                        BLACK.stroke_width(2),
                    ),
                    PathElement::new(vec![(m, y0), (m, y1)], BLACK.stroke_width(1)),
                ])
                .map_err(e)?;
        }
        // The names beside their bars, right-aligned against the axis.
        let label = ("sans-serif", 13)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Right, VPos::Center));
        for (k, r) in rows.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(0.0, (n - 1 - k) as f64 + 0.5));
            root.draw(&Text::new(r.name.clone(), (px - 6, py), label.clone()))
                .map_err(e)?;
        }
        for name in &names {
            let c = colour(name);
            chart
                .draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())
                .map_err(e)?
                .label(*name)
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], c.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &str, passes: &[(&str, f64)], p95: f64) -> PlotRow {
        PlotRow {
            name: name.into(),
            median: passes.iter().map(|p| p.1).sum(),
            p95,
            passes: passes.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
        }
    }

    #[test]
    fn every_technique_and_pass_is_drawn() {
        let rows = [
            row("torus", &[("main", 2.0)], 2.5),
            row("deferred", &[("gbuffer", 3.0), ("lights", 1.0)], 5.0),
        ];
        let svg = bench_svg(&rows, "test <chart>").unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{svg}"
        );
        for text in [
            "torus",
            "deferred",
            "gbuffer",
            "lights",
            "main",
            "test &lt;chart&gt;",
        ] {
            assert!(svg.contains(text), "{text} missing");
        }
        // One filled rectangle a pass, in that pass's colour; gbuffer and main differ.
        let fill = |c: RGBColor| format!("fill=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2);
        assert!(svg.matches(&fill(PALETTE[0])).count() >= 2);
        assert!(svg.contains(&fill(PALETTE[1])));
        assert!(svg.contains(&fill(PALETTE[2])));
    }

    #[test]
    fn nothing_or_odd_numbers_do_not_panic() {
        assert!(bench_svg(&[], "x").is_err());
        let odd = [
            row("a", &[("p", f64::NAN)], f64::INFINITY),
            row("b", &[], 0.0),
        ];
        assert!(bench_svg(&odd, "x").is_ok());
    }
}
