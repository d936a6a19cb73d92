//! `shadowlab tradeoff`: every technique's knob swept on the overview's state (the
//! plot's [`Sweep`], run to the end), as CSV or as the plot in SVG: the overview's
//! subcommand of the CLI ([`crate::course::command`]).

use super::sweep::Sweep;
use super::tradeoff;
use crate::course::command::{LessonCommand, Output, Run};
use crate::course::lesson::State;
use crate::gpu::Gpu;

pub const COMMAND: LessonCommand = LessonCommand {
    name: "tradeoff",
    help: "every technique's knob swept: cost against error\n\
           (FILE.csv: one line per state; FILE.svg: the plot)",
    formats: &["csv", "svg"],
    size: tradeoff::SIZE,
    run,
};

fn run(gpu: &Gpu, overview: &State, args: &Run) -> Result<Output, String> {
    let (w, h) = args.size;
    let mut sweep = Sweep::new((w, h));
    let start = web_time::Instant::now();
    while sweep.stopped().is_none() && sweep.problem.is_none() {
        sweep.update(gpu, overview, None);
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| format!("waiting for the GPU: {e}"))?;
    }
    if let Some(problem) = &sweep.problem {
        return Err(problem.clone());
    }
    let points: Vec<tradeoff::Point> = sweep.points().map(|(_, p)| p.clone()).collect();
    let info = &gpu.adapter_info;
    let text = if args.format == "svg" {
        let state = if args.settings.is_empty() {
            "default state".to_string()
        } else {
            let set: Vec<String> = args.settings.iter().map(|(k, v)| format!("{k}={v}")).collect();
            format!("state {}", set.join(" "))
        };
        let software = if info.device_type == wgpu::DeviceType::Cpu { ", a software GPU" } else { "" };
        let caption = format!(
            "Measured by `shadowlab tradeoff` at {w}x{h} on {} ({:?}{software}), in the overview's {state}.",
            info.name, info.backend,
        );
        tradeoff::svg(&points, tradeoff::Axis::Time, &caption, sweep.timed_on_gpu())
    } else {
        tradeoff::csv(&points)
    };
    let summary =
        format!("{} states in {:.1} s on {}", points.len(), start.elapsed().as_secs_f64(), info.name);
    Ok(Output { text, summary })
}
