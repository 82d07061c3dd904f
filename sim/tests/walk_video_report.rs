//! `slipwalk walk --video`: a short, small video of a walk and of a fall, and `report.html`
//! opened in headless Chromium (a screenshot that shows the video, no console errors).
//!
//! Needs EGL with Mesa and Debian's `chromium` (`cargo xtask setup` installs both; another
//! browser binary: `$SLIPWALK_CHROMIUM`).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use mujoco_rs::renderer::png;
use slipwalk_sim::frame_overlay;

/// Video size and rate of the tests: 240 × 136 at 20 fps keeps them to seconds.
const SIZE: &str = "240x136@20";
const WIDTH: usize = 240;
const HEIGHT: usize = 136;

fn out_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn walk(dir: &Path, extra: &[&str]) -> serde_json::Value {
    let output = Command::new(env!("CARGO_BIN_EXE_slipwalk"))
        .args(["walk", "--scene", "flat", "--inprocess", "--video"])
        .args(["--video-size", SIZE, "--out"])
        .arg(dir)
        .args(extra)
        .output()
        .expect("run slipwalk");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "slipwalk failed: {}\n{stdout}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        stdout.contains("video: "),
        "no video line on stdout:\n{stdout}"
    );
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("JSON")
}

/// The GIF's frames as shown (RGBA, each composited over the previous).
fn gif_frames(path: &Path) -> Vec<Vec<u8>> {
    let bytes = std::fs::read(path).expect("walk.gif");
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(bytes.as_slice()).expect("a GIF");
    assert_eq!(
        (decoder.width() as usize, decoder.height() as usize),
        (WIDTH, HEIGHT)
    );
    let mut canvas = vec![0u8; WIDTH * HEIGHT * 4];
    let mut frames = Vec::new();
    while let Some(f) = decoder.read_next_frame().expect("a frame") {
        let (fw, left, top) = (f.width as usize, f.left as usize, f.top as usize);
        for (i, px) in f.buffer.chunks_exact(4).enumerate() {
            if px[3] != 0 {
                let dst = 4 * ((top + i / fw) * WIDTH + left + i % fw);
                canvas[dst..dst + 4].copy_from_slice(px);
            }
        }
        frames.push(canvas.clone());
    }
    frames
}

/// Pixels of the bottom `rows` rows of an RGBA frame that are the banner's colour.
fn banner_pixels(frame: &[u8], rows: usize) -> usize {
    frame[4 * WIDTH * (HEIGHT - rows)..]
        .chunks_exact(4)
        .filter(|p| p[..3] == frame_overlay::BANNER)
        .count()
}

/// The most common colour of an RGBA frame and how many pixels have it.
fn dominant(frame: &[u8]) -> ([u8; 3], usize) {
    let mut counts = std::collections::HashMap::new();
    for p in frame.chunks_exact(4) {
        *counts.entry([p[0], p[1], p[2]]).or_insert(0usize) += 1;
    }
    counts
        .into_iter()
        .max_by_key(|&(c, n)| (n, c))
        .expect("pixels")
}

fn chromium() -> PathBuf {
    let path = std::env::var_os("SLIPWALK_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    assert!(
        path.exists(),
        "{} not found: install Debian's chromium (`cargo xtask setup`) or set SLIPWALK_CHROMIUM",
        path.display()
    );
    path
}

/// Open `page` in headless Chromium: its screenshot (RGB, 1280 × 1400) and stderr.
fn screenshot(page: &Path, dir: &Path) -> (Vec<u8>, String) {
    let shot = dir.join("screenshot.png");
    let profile = dir.join("chromium-profile");
    let mut child = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1280,1400",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--screenshot={}", shot.display()))
        .arg(format!("file://{}", page.display()))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start chromium");
    let deadline = Instant::now() + Duration::from_secs(90);
    while child.try_wait().expect("chromium").is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("chromium did not finish within 90 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let output = child.wait_with_output().expect("chromium");
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(output.status.success(), "chromium failed:\n{stderr}");
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&shot).expect("screenshot"),
    ));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader.next_frame(&mut buf).expect("pixels");
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("screenshot colour type {other:?}"),
    };
    let rgb = buf[..info.buffer_size()]
        .chunks_exact(channels)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    (rgb, stderr)
}

/// Renders in Chromium without console errors, and the screenshot shows the video: at least
/// half a frame's worth of pixels of its dominant colour, and is not blank.
fn check_in_browser(dir: &Path, first_frame: &[u8]) {
    let (rgb, log) = screenshot(&dir.join("report.html"), dir);
    for bad in [
        "Uncaught",
        "CONSOLE(",
        ":ERROR:CONSOLE",
        "Not allowed to load",
    ] {
        let line = log.lines().find(|l| l.contains(bad));
        assert!(line.is_none(), "console error in the page: {line:?}");
    }
    let (colour, n) = dominant(first_frame);
    let shown = rgb.chunks_exact(3).filter(|p| **p == colour).count();
    assert!(
        shown >= n / 2,
        "the video's dominant colour {colour:?} ({n} px a frame) covers {shown} px of the page"
    );
    let (_, white) = dominant(
        &rgb.chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect::<Vec<_>>(),
    );
    assert!(white < rgb.len() / 3 * 95 / 100, "the screenshot is blank");
}

#[test]
fn a_flat_walk_video_and_report_render() {
    let dir = out_dir("video_flat");
    let summary = walk(&dir, &["--duration", "1.2"]);
    assert_eq!(summary["fell"], false);
    let video = &summary["video"];
    assert_eq!(video["fps"], 20);
    assert_eq!(video["frames"], 24, "1.2 s at 20 fps");
    assert!(video["render_fps"].as_f64().unwrap() > 0.5, "{video}");
    let frames = gif_frames(&dir.join("walk.gif"));
    assert_eq!(frames.len(), 24);
    assert!(frames.first() != frames.last(), "the robot never moved");
    assert!(
        frames.iter().all(|f| banner_pixels(f, 6) == 0),
        "a banner without a fall"
    );
    let html = std::fs::read_to_string(dir.join("report.html")).expect("report.html");
    assert!(html.contains("data:image/gif;base64,"));
    assert_eq!(
        html.matches("data:image/png;base64,").count(),
        4,
        "Figs. 7–9 and the contact forces"
    );
    assert!(html.contains("<table id=\"steps\">") && html.contains("<table id=\"summary\">"));
    assert!(
        !html.contains("src=\"http") && !html.contains("<script"),
        "not self-contained"
    );
    check_in_browser(&dir, &frames[0]);
}

#[test]
fn a_fall_ends_the_video_on_a_held_banner() {
    let dir = out_dir("video_fall");
    // A 10 N·s backward push at 0.6 s, in the start-up push: it pitches over at ≈ 0.80 s.
    let summary = walk(&dir, &["--duration", "2", "--push", "0.6,-10"]);
    assert_eq!(summary["fell"], true);
    let fell_at = summary["fall_time_s"].as_f64().unwrap();
    let rendered = summary["video"]["frames"].as_u64().unwrap() as usize;
    // Every 50 ms up to the fall, and the fall's tick (unless it was one of them).
    let due = (fell_at * 20.0 + 1e-6).floor() as usize + 1;
    assert!(
        (due..=due + 1).contains(&rendered),
        "{rendered} frames to the fall at {fell_at} s"
    );
    let frames = gif_frames(&dir.join("walk.gif"));
    assert_eq!(frames.len(), rendered + 1, "the fall's frame is held");
    let last = frames.last().unwrap();
    assert!(
        banner_pixels(last, 6) > WIDTH * 5,
        "no fall banner at the end"
    );
    assert!(
        frames[..rendered - 1]
            .iter()
            .all(|f| banner_pixels(f, 6) == 0)
    );
    let html = std::fs::read_to_string(dir.join("report.html")).expect("report.html");
    assert!(
        html.contains("class=\"banner fall\""),
        "no fall banner in the report"
    );
    assert!(
        html.contains("<tr class=\"fall\">"),
        "no fall row in the step table"
    );
    check_in_browser(&dir, &frames[0]);
}
