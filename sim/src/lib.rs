//! Scenarios, metrics and plots of the `slipwalk` binary.

pub mod actuator_map;
pub mod csv;
pub mod fall;
pub mod frame_overlay;
pub mod gif_writer;
pub mod ground_truth;
pub mod measurement;
pub mod name_binding;
pub mod plot;
pub mod plugin_actuators;
pub mod plugin_library;
pub mod push;
pub mod robot_preset;
pub mod scene;
pub mod sensor_map;
pub mod sensor_noise;
pub mod slip_experiment;
pub mod stats;
pub mod walk;
pub mod walk_html;
pub mod walk_log;
pub mod walk_plots;
pub mod walk_report;
pub mod walk_summary;
pub mod walk_video;
pub mod walker;
