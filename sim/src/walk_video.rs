//! `slipwalk walk --video`: the run rendered offscreen (MuJoCo's renderer over EGL; Mesa's
//! llvmpipe without a GPU) through a camera that tracks the robot's CoM from its right side,
//! slightly above, into an animated GIF (`walk.gif`) that plays in simulated real time. Each frame carries an overlay of
//! time, distance, true CoM speed, gait phase and the current ks1/ks2; a fall ends the video
//! on a held frame with a red banner. A row of thin posts every 0.5 m behind the track (taller
//! every metre) and a sky-coloured backdrop, drawn by the renderer and not part of the model,
//! make the walk's progress visible on flat ground.
//!
//! No GL context exists unless a [`VideoRecorder`] is made, so runs without `--video` pay nothing.

use std::time::Instant;

use mujoco_rs::prelude::*;
use mujoco_rs::renderer::MjRenderer;
use slipwalk::model::Foot;

use crate::fall::FallReason;
use crate::frame_overlay;
use crate::gif_writer::GifWriter;
use crate::walk::TickRecord;

/// The name of the video file in a run's directory.
pub const VIDEO_FILE: &str = "walk.gif";
/// The camera, as `summary.json` names it.
pub const CAMERA: &str = "tracking the CoM, right side";
/// Camera distance per metre of the CoM's standing height.
const CAMERA_DISTANCE: f64 = 3.4;
/// Camera elevation (degrees, negative: looking down).
const CAMERA_ELEVATION: f64 = -10.0;
/// Backdrop colour (the renderer's background is black).
const SKY: [f32; 4] = [0.72, 0.82, 0.92, 1.0];
/// How long the last frame of a fall stays on screen (1/100 s).
const FALL_HOLD_CS: u16 = 250;
/// Spacing of the background posts (m).
const POST_SPACING: f64 = 0.5;
/// Posts start this far behind the start and end this far past the desired distance (m).
const POST_MARGIN: f64 = 3.0;
/// At most this many posts.
const MAX_POSTS: usize = 400;

/// Frame rate and size of the video.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VideoSettings {
    /// Frames per simulated second; must divide 100 (GIF delays are in 1/100 s).
    pub fps: u32,
    pub width: u32,
    pub height: u32,
}

impl Default for VideoSettings {
    /// 25 fps at 480 × 270: a 20 s walk renders in about a minute on 2 cores with llvmpipe.
    fn default() -> Self {
        Self {
            fps: 25,
            width: 480,
            height: 270,
        }
    }
}

impl std::str::FromStr for VideoSettings {
    type Err = String;

    /// `WIDTHxHEIGHT[@FPS]`, e.g. `480x270@25`.
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("{s:?}: expected WIDTHxHEIGHT[@FPS], e.g. 480x270@25");
        let (size, fps) = s.split_once('@').unwrap_or((s, "25"));
        let (w, h) = size.split_once('x').ok_or_else(bad)?;
        let settings = Self {
            width: w.trim().parse().map_err(|_| bad())?,
            height: h.trim().parse().map_err(|_| bad())?,
            fps: fps.trim().parse().map_err(|_| bad())?,
        };
        settings.validate()?;
        Ok(settings)
    }
}

impl VideoSettings {
    fn validate(&self) -> Result<(), String> {
        if self.fps == 0 || 100 % self.fps != 0 {
            return Err(format!(
                "{} fps: the frame rate must divide 100 (e.g. 10, 20, 25, 50)",
                self.fps
            ));
        }
        if !(16..=4096).contains(&self.width) || !(16..=4096).contains(&self.height) {
            return Err(format!(
                "{}x{} px: width and height must be within 16..4096",
                self.width, self.height
            ));
        }
        Ok(())
    }
}

/// What the video cost and holds, for `summary.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct VideoStats {
    pub file: &'static str,
    pub camera: &'static str,
    pub width: u32,
    pub height: u32,
    /// Frames per simulated (and played) second.
    pub fps: u32,
    /// Rendered frames.
    pub frames: usize,
    /// Frames per wall-clock second of rendering, overlay and encoding together.
    pub render_fps: f64,
    /// Wall time of scene update, rendering and pixel read-back (s).
    pub render_s: f64,
    /// Wall time of the overlay and the GIF encoding (s).
    pub encode_s: f64,
    pub bytes: usize,
}

/// A finished video.
#[derive(Debug, Clone, PartialEq)]
pub struct Video {
    pub gif: Vec<u8>,
    pub stats: VideoStats,
}

/// Renders a run's frames as it goes.
pub struct VideoRecorder {
    renderer: MjRenderer,
    gif: GifWriter,
    settings: VideoSettings,
    /// Simulated time of the next frame.
    next: f64,
    /// Frames rendered (the GIF also holds a 1-pixel frame after a fall).
    rendered: usize,
    render_s: f64,
    encode_s: f64,
}

impl VideoRecorder {
    /// A GL context and renderer for `model`, tracking the subtree CoM of `body` (standing
    /// at `com_height` m), the background posts laid out for a walk of `distance` m.
    pub fn new(
        model: &MjModel,
        settings: VideoSettings,
        body: usize,
        com_height: f64,
        distance: f64,
    ) -> Result<Self, String> {
        settings.validate()?;
        let global = &model.vis().global;
        let (max_w, max_h) = (global.offwidth as u32, global.offheight as u32);
        if settings.width > max_w || settings.height > max_h {
            return Err(format!(
                "the video's {}x{} px exceed the scene's offscreen buffer {max_w}x{max_h}: \
                 set <visual><global offwidth=.. offheight=../></visual> or a smaller size",
                settings.width, settings.height
            ));
        }
        let mut camera = MjvCamera::new_tracking(body);
        camera.distance = CAMERA_DISTANCE * com_height.abs().max(0.1);
        camera.azimuth = 90.0;
        camera.elevation = CAMERA_ELEVATION;
        let posts = post_positions(distance);
        let mut renderer = MjRenderer::builder()
            .width(settings.width)
            .height(settings.height)
            .num_visual_user_geom(posts.len() as u32 + 1)
            .camera(camera)
            .build(model)
            .map_err(|e| {
                let cause = std::error::Error::source(&e)
                    .map(|s| format!(": {s}"))
                    .unwrap_or_default();
                format!(
                    "offscreen rendering is not available ({e}{cause}); it needs EGL with \
                     Mesa (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri; `cargo xtask setup`)"
                )
            })?;
        let scene = renderer.user_scene_mut();
        let span = distance.abs() + 4.0 * POST_MARGIN + 50.0 * com_height.abs();
        // SAFETY: a decoration geom without material or texture (matid, texid stay -1).
        unsafe {
            scene.try_create_geom(
                MjtGeom::mjGEOM_BOX,
                Some([span, 0.05, span]),
                Some([distance / 2.0, 20.0 * com_height.abs().max(0.1), 0.0]),
                None,
                Some(SKY),
            )
        }
        .map_err(|e| format!("backdrop: {e}"))?
        .emission = 1.0;
        for (i, &x) in posts.iter().enumerate() {
            let major = (x / (2.0 * POST_SPACING)).round() * 2.0 * POST_SPACING == x;
            let rgba = if major {
                [0.25, 0.3, 0.4, 1.0]
            } else {
                [0.6, 0.65, 0.75, 1.0]
            };
            let half_height = if major { 0.6 } else { 0.45 };
            // SAFETY: a decoration geom without material or texture (matid, texid stay -1).
            unsafe {
                scene.try_create_geom(
                    MjtGeom::mjGEOM_BOX,
                    Some([0.006, 0.006, half_height]),
                    Some([x, 1.0, half_height - 0.3]),
                    None,
                    Some(rgba),
                )
            }
            .map_err(|e| format!("post {i}: {e}"))?;
        }
        let delay_cs = (100 / settings.fps) as u16;
        let gif = GifWriter::new(
            settings.width,
            settings.height,
            delay_cs,
            &frame_overlay::COLOURS,
        )
        .map_err(|e| e.to_string())?;
        Ok(Self {
            renderer,
            gif,
            settings,
            next: 0.0,
            rendered: 0,
            render_s: 0.0,
            encode_s: 0.0,
        })
    }

    /// Render a frame of `data` (kinematics current) if `tick` is due one. A `fall` renders
    /// this tick's frame with a banner and holds it.
    pub fn capture<M: mujoco_rs::wrappers::mj_model::traits::ModelType>(
        &mut self,
        data: &mut MjData<M>,
        tick: &TickRecord,
        fall: Option<FallReason>,
    ) -> Result<(), String> {
        if tick.time + 1e-9 < self.next && fall.is_none() {
            return Ok(());
        }
        self.next += 1.0 / f64::from(self.settings.fps);
        let t0 = Instant::now();
        self.renderer.sync_data(data).map_err(|e| e.to_string())?;
        self.renderer.render().map_err(|e| e.to_string())?;
        let mut rgb = self
            .renderer
            .rgb_flat()
            .ok_or("the renderer returned no RGB image")?
            .to_vec();
        let t1 = Instant::now();
        let banner = fall.map(|r| format!("FELL at t = {:.2} s: {r}", tick.time));
        frame_overlay::draw(
            &mut rgb,
            (self.settings.width, self.settings.height),
            &overlay_lines(tick),
            banner.as_deref(),
        )?;
        self.gif.push(&rgb).map_err(|e| e.to_string())?;
        if fall.is_some() {
            self.gif.hold(FALL_HOLD_CS).map_err(|e| e.to_string())?;
        }
        self.rendered += 1;
        self.render_s += (t1 - t0).as_secs_f64();
        self.encode_s += t1.elapsed().as_secs_f64();
        Ok(())
    }

    /// The GIF and its figures.
    pub fn finish(self) -> Result<Video, String> {
        let rendered = self.rendered;
        let gif = self.gif.finish().map_err(|e| e.to_string())?;
        let wall = self.render_s + self.encode_s;
        Ok(Video {
            stats: VideoStats {
                file: VIDEO_FILE,
                camera: CAMERA,
                width: self.settings.width,
                height: self.settings.height,
                fps: self.settings.fps,
                frames: rendered,
                render_fps: rendered as f64 / wall.max(f64::MIN_POSITIVE),
                render_s: self.render_s,
                encode_s: self.encode_s,
                bytes: gif.len(),
            },
            gif,
        })
    }
}

/// x of the background posts for a walk of `distance` m.
fn post_positions(distance: f64) -> Vec<f64> {
    let end = distance.max(0.0) + POST_MARGIN;
    (0..MAX_POSTS)
        .map(|i| -POST_MARGIN + i as f64 * POST_SPACING)
        .take_while(|&x| x <= end)
        .collect()
}

/// The overlay's lines for a tick: time and distance, true CoM speed, gait phase, ks.
pub fn overlay_lines(tick: &TickRecord) -> Vec<String> {
    let d = &tick.diagnostics;
    let stance = match d.stance {
        Some(Foot::Right) => "right stance",
        Some(Foot::Left) => "left stance",
        None => "no stance",
    };
    vec![
        format!("t {:5.2} s   x {:5.2} m", tick.time, tick.truth.com[0]),
        format!(
            "v {:5.2} m/s (desired {:.2})",
            tick.truth.com_vel[0], tick.desired_speed
        ),
        format!("step {}  {stance}  {:.2} s", d.step, d.phase),
        format!("ks {:.0} / {:.0} N/m", d.spring[0], d.spring[1]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_parse_and_validate() {
        let s: VideoSettings = "320x180@20".parse().unwrap();
        assert_eq!(
            s,
            VideoSettings {
                width: 320,
                height: 180,
                fps: 20
            }
        );
        assert_eq!("480x270".parse::<VideoSettings>().unwrap().fps, 25);
        assert!("480x270@30".parse::<VideoSettings>().is_err());
        assert!("480".parse::<VideoSettings>().is_err());
        assert!("8x8".parse::<VideoSettings>().is_err());
    }

    #[test]
    fn posts_cover_the_walk() {
        let p = post_positions(6.0);
        assert_eq!(p.first(), Some(&-POST_MARGIN));
        assert!(*p.last().unwrap() >= 6.0 + POST_MARGIN - POST_SPACING);
        assert_eq!(post_positions(1e9).len(), MAX_POSTS);
    }
}
