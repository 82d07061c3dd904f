//! `report.html`: one self-contained page of a walk — the outcome (a red banner for a fall),
//! the video, the summary table, the figures (Figs. 7–9 analogues and the contact forces) and the step table. Images
//! are embedded as base64 `data:` URLs; the page loads nothing and runs no script.

use std::fmt::Write as _;

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD;
use slipwalk::model::Foot;

use crate::markup_escape::escape;
use crate::walk::WalkRun;

/// A PNG figure for the page: its caption and bytes.
pub struct Figure<'a> {
    pub caption: &'a str,
    pub png: &'a [u8],
}

fn number(v: f64) -> String {
    if !v.is_finite() {
        "–".into()
    } else if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:.3e}")
    } else {
        format!("{:.4}", v)
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_owned()
    }
}

/// `summary.json`'s fields as (dotted key, value) rows.
fn flatten(prefix: &str, value: &serde_json::Value, rows: &mut Vec<(String, String)>) {
    use serde_json::Value;
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_owned()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match value {
        Value::Object(map) => map.iter().for_each(|(k, v)| flatten(&key(k), v, rows)),
        Value::Array(items) if items.iter().all(|v| !v.is_object()) => {
            let text: Vec<String> = items.iter().map(scalar).collect();
            rows.push((prefix.to_owned(), format!("[{}]", text.join(", "))));
        }
        Value::Array(items) => items
            .iter()
            .enumerate()
            .for_each(|(i, v)| flatten(&key(&i.to_string()), v, rows)),
        v => rows.push((prefix.to_owned(), scalar(v))),
    }
}

fn scalar(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => "–".into(),
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), number),
        v => v.to_string(),
    }
}

fn outcome(run: &WalkRun) -> (String, &'static str) {
    let s = &run.summary;
    match (s.fall_reason, s.fall_time_s) {
        (Some(reason), Some(t)) => (
            format!(
                "FELL at t = {t:.2} s: {reason} — after {} steps and {:.2} m",
                s.steps, s.distance_m
            ),
            "fall",
        ),
        _ => (
            format!(
                "Walked {:.2} s: {} steps, {:.2} m at {:.3} m/s (desired {})",
                s.duration_s,
                s.steps,
                s.distance_m,
                s.mean_speed_mps,
                s.desired_speeds()
            ),
            "ok",
        ),
    }
}

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em auto;max-width:1400px;color:#222}\
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:1.5em}\
.banner{padding:.7em 1em;font-size:1.2em;font-weight:bold;color:#fff;border-radius:4px}\
.ok{background:#2a7d3b}.fall{background:#c81e1e}\
table{border-collapse:collapse;font-size:.85em}td,th{border:1px solid #ccc;padding:2px 8px}\
th{background:#eee;position:sticky;top:0}td.n{text-align:right;font-variant-numeric:tabular-nums}\
tr.fall td{background:#fdd}img{max-width:100%;border:1px solid #ccc}\
.steps{max-height:30em;overflow:auto;display:inline-block}";

/// The page of `run`: `video_gif` is the video's bytes (none: the page says how to make one),
/// `figures` the plots in order.
pub fn report_html(run: &WalkRun, video_gif: Option<&[u8]>, figures: &[Figure]) -> String {
    let s = &run.summary;
    let (text, class) = outcome(run);
    let mut page = String::new();
    let _ = write!(
        page,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>slipwalk walk: {scene}</title><style>{STYLE}</style></head><body>\n\
         <h1>slipwalk walk — scene <code>{scene}</code>, robot {robot}, {qp} QP</h1>\n\
         <div class=\"banner {class}\" id=\"outcome\">{text}</div>\n<h2>Video</h2>\n",
        scene = escape(&s.scene),
        robot = s.robot,
        qp = escape(s.qp),
        text = escape(&text),
    );
    match (video_gif, &s.video) {
        (Some(gif), Some(v)) => {
            let _ = write!(
                page,
                "<p>Camera {}, {}×{} px at {} fps in simulated \
                 real time ({} frames, rendered at {:.1} frames/s).</p>\n\
                 <img id=\"video\" alt=\"the walk\" width=\"{}\" height=\"{}\" \
                 src=\"data:image/gif;base64,{}\">\n",
                v.camera,
                v.width,
                v.height,
                v.fps,
                v.frames,
                v.render_fps,
                v.width,
                v.height,
                STANDARD.encode(gif)
            );
        }
        _ => page
            .push_str("<p id=\"video\">No video: run <code>slipwalk walk … --video</code>.</p>\n"),
    }
    page.push_str("<h2>Figures</h2>\n");
    for f in figures {
        let _ = writeln!(
            page,
            "<figure><img alt=\"{c}\" src=\"data:image/png;base64,{}\">\
             <figcaption>{c}</figcaption></figure>",
            STANDARD.encode(f.png),
            c = escape(f.caption)
        );
    }
    page.push_str("<h2>Summary</h2>\n<table id=\"summary\">\n");
    let mut rows = Vec::new();
    if let Ok(value) = serde_json::to_value(s) {
        flatten("", &value, &mut rows);
    }
    for (k, v) in rows {
        let _ = writeln!(
            page,
            "<tr><th>{}</th><td class=\"n\">{}</td></tr>",
            escape(&k),
            escape(&v)
        );
    }
    page.push_str("</table>\n");
    step_table(run, &mut page);
    page.push_str("</body></html>\n");
    page
}

fn step_table(run: &WalkRun, page: &mut String) {
    let _ = write!(
        page,
        "<h2>Steps ({})</h2>\n<div class=\"steps\"><table id=\"steps\">\n<tr><th>n</th>\
         <th>t (s)</th><th>stance</th><th>period (s)</th><th>length (m)</th><th>ks1 (N/m)</th>\
         <th>ks2 (N/m)</th><th>b1 (N s/m)</th><th>b2 (N s/m)</th><th>true v_x (m/s)</th>\
         <th>solve (µs)</th><th>converged</th></tr>\n",
        run.steps.len()
    );
    for st in &run.steps {
        let stance = match st.stance {
            Some(Foot::Right) => "right",
            Some(Foot::Left) => "left",
            None => "",
        };
        let _ = write!(page, "<tr><td class=\"n\">{}</td>", st.n);
        let _ = write!(
            page,
            "<td class=\"n\">{}</td><td>{stance}</td>",
            number(st.time)
        );
        for v in [st.period, st.length]
            .into_iter()
            .chain(st.spring)
            .chain([st.com_vel[0], st.touchdown.solve_us])
        {
            let _ = write!(page, "<td class=\"n\">{}</td>", number(v));
        }
        let _ = writeln!(page, "<td>{}</td></tr>", st.touchdown.converged);
    }
    if let (Some(reason), Some(t)) = (run.summary.fall_reason, run.summary.fall_time_s) {
        let _ = writeln!(
            page,
            "<tr class=\"fall\"><td></td><td class=\"n\">{}</td><td colspan=\"10\">fell: {}</td></tr>",
            number(t),
            escape(&reason.to_string())
        );
    }
    page.push_str("</table></div>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_escapes() {
        assert_eq!(number(0.30000), "0.3");
        assert_eq!(number(12.0), "12");
        assert_eq!(number(1.5e6), "1.500e6");
        assert_eq!(number(f64::NAN), "–");
        assert_eq!(escape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
    }

    #[test]
    fn summary_fields_flatten_to_dotted_rows() {
        let v = serde_json::json!({"a": 1.0, "b": {"c": [1.0, 2.0], "d": null}, "e": [{"f": "x"}]});
        let mut rows = Vec::new();
        flatten("", &v, &mut rows);
        let rows: Vec<(&str, &str)> = rows.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
        assert_eq!(
            rows,
            [("a", "1"), ("b.c", "[1, 2]"), ("b.d", "–"), ("e.0.f", "x")]
        );
    }
}
