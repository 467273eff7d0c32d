"""lwr-report: figures and tables from an lwr-sim / lwr-batch HDF5 file.

For every run: position error, orientation error, residuals with the
thresholds drawn, control torques with the torque limits, and contact force
with the contact link (the paper's Figs. 2-12), the mode intervals shaded and
named in the legend, as PNG and PDF; the observer's accuracy (r against the
first-order filter of every torque the controller's model does not know);
the joints' positions and speeds against their limits (the model file stored
in the output); one figure comparing the runs; a scene figure like the
paper's Fig. 1 (the arm's capsules and the sphere at t = 0, at first
contact, at peak force and at the end, with the elbow's trace); and the summary as CSV
(summary.csv: every /summary column, floats as repr, NaN as nan).
Units: SI in the file; mm, degrees and N*m on the axes. Joints and links 1..7.

Batch files (written by lwr-batch, or more than 20 runs) also get analysis
figures: the trade-off of peak contact force against max position error
(Pareto front over the controller settings, pareto_front.csv), heat maps of metrics over two varied
parameters, line plots of a metric against the parameter of one- and
two-parameter sweeps (sweep_<param>), histograms of Monte-Carlo samples (grids with a [sample]
section), and for detection studies (/summary column monitor.r_low_scale) an
ROC-style figure (detection_roc.csv), and for the claims study (a /study/claims
group) the distributions of its test 2 / test 1 ratios with the paper's marked,
force ratio against position-error ratio by stiffness and link, and the shares
by group (claims_groups.csv), and for the pipeline study (a /study/pipeline
group) the isolation's confusion matrix per noise level and the distributions
of the per-case scores by link (pipeline_groups.csv). Per-run figures are drawn for at most
20 runs unless --run-figures all (or --runs). What a batch varies is read
from the file's root attributes varied_options, sampled_options,
parameter_columns and parameter_units (and the options' roles from
varied_roles and sampled_roles: without them every varied option counts as
a controller option), mode names from the attribute names
of each run's mode dataset (docs/schema.md); a file without them is refused.

Usage: lwr-report FILE.h5 [--out DIR] [--runs test1,test2] [--formats png,pdf]
       [--run-figures auto|all|none] [--analysis auto|on|off]
       [--heatmap METRIC:PARAM_X:PARAM_Y]... [--histograms auto|on|off]
       [--histogram-metrics m1,m2] [--roc-x auto|count|fraction]
       [--animate [RUNS]] [--animate-speed S] [--animate-fps F] [--viewer]

--animate writes <run>_animation.mp4 (H.264) and <run>_animation.gif for the
selected runs (or the comma-separated RUNS) with time series: the capsules,
the obstacles, the paths, the contact force arrows, the mode and the residuals
(animation.py; needs ffmpeg). --viewer (or --html) writes run.html, one
self-contained page (three.js embedded when the project is built, works
offline) with the runs' 3-D scene (one run, side by side or overlaid), a time
slider, play and speed, and the mode, residual, force and error plots
(viewer.py).
Exit codes: 0 success, 1 the figures could not be written (e.g. a full disk:
nothing is left behind), 2 bad input (missing or unreadable file, unknown run,
unknown metric or parameter, a file without the attributes above, a run
without the attributes or datasets its figures need, --out naming a file or a
place that cannot be written, --model not a readable model file).
"""
import argparse
import os
import sys

from . import (animation, batch_figures, claims_figures, detection_figures, integrator_figures, pipeline_figures,
               sweep_figures, viewer)
from .io import BatchData, ReportInputError, RunView, check_run, is_batch, open_file, run_names, write_summary_csv
from .kinematics import DEFAULT_MODEL, Arm
from .output import ReportWriteError, Staging
from .run_figures import RunSeries, comparison_figure, run_figures
from .urdf_arm import UrdfArm

MAX_AUTO_RUN_FIGURES = 20
FORMATS = ("png", "pdf", "svg")


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="lwr-report", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("file", help="HDF5 file written by lwr-sim or lwr-batch")
    ap.add_argument("--out", default=None, help="output directory (default: FILE without .h5, plus _figures)")
    ap.add_argument("--runs", default=None, help="comma-separated run names for the per-run figures (default: all)")
    ap.add_argument("--formats", default="png,pdf", help="figure formats (default png,pdf)")
    ap.add_argument("--model", default=DEFAULT_MODEL, help="model file for the scene figure (default: the shipped one)")
    ap.add_argument("--robot", default=None, metavar="NAME|FILE.urdf",
                    help="a robot from a URDF for the scene figure instead of --model (model.robot, docs/model.md)")
    ap.add_argument("--run-figures", default="auto", choices=["auto", "all", "none"],
                    help=f"per-run figures: auto = when at most {MAX_AUTO_RUN_FIGURES} runs are selected "
                         "(or --runs is given), all, none")
    ap.add_argument("--analysis", default="auto", choices=["auto", "on", "off"],
                    help="batch analysis figures (trade-off, heat maps, histograms, ROC): auto = for batch files")
    ap.add_argument("--heatmap", action="append", default=[], metavar="METRIC:PARAM_X:PARAM_Y",
                    help="heat map of a /summary metric over two varied parameters (repeatable; "
                         "replaces the default heat maps)")
    ap.add_argument("--histograms", default="auto", choices=["auto", "on", "off"],
                    help="histograms of metrics: auto = when the grid has a [sample] section "
                         "(or, for a file not written by lwr-batch, at least 20 runs)")
    ap.add_argument("--roc-x", default="auto", choices=["auto", "count", "fraction"],
                    help="false-alarm axis of the ROC figure: count = false alarms per run (false_alarm_count), "
                         "fraction = false_alarm_tick_fraction; auto = fraction when the file has it "
                         "(monotone in the thresholds)")
    ap.add_argument("--histogram-metrics", default=None, help="comma-separated /summary metrics for the histograms")
    ap.add_argument("--animate", nargs="?", const="", default=None, metavar="RUNS",
                    help="MP4 and GIF animations of the selected runs, or of the comma-separated RUNS")
    ap.add_argument("--animate-speed", type=float, default=0.2, metavar="S",
                    help="run seconds per video second: 1 real time, 0.2 (default) five times slower; (0, 10]")
    ap.add_argument("--animate-fps", type=int, default=25, metavar="F",
                    help="MP4 frames per second (default 25; the GIF has half); 2..60")
    ap.add_argument("--viewer", "--html", dest="viewer", action="store_true",
                    help="write run.html: a self-contained interactive 3-D viewer of the selected runs "
                         "(--html: the same)")
    return ap.parse_args(argv)


def selected_runs(f, args):
    names = run_names(f)
    if args.runs:
        wanted = args.runs.split(",")
        for w in wanted:
            if w not in names:
                raise ReportInputError(f"--runs: no run '{w}' in {args.file}; allowed: {', '.join(names)}")
        names = wanted
    return names


def selected_formats(args):
    formats = [x for x in args.formats.split(",") if x]
    for fmt in formats:
        if fmt not in FORMATS:
            raise ReportInputError(f"--formats: '{fmt}' is not allowed; allowed: {', '.join(FORMATS)}")
    return formats


class AnalysisPlan:
    """What the batch analysis draws, checked before anything is written."""

    def __init__(self, f, args):
        self.on = args.analysis == "on" or (args.analysis == "auto" and (is_batch(f) or bool(args.heatmap)))
        self.data = BatchData(f, args.file) if (self.on or args.heatmap or args.histogram_metrics) else None
        self.heatmaps = []
        for spec in args.heatmap:
            try:
                self.heatmaps.append(batch_figures.check_heatmap(self.data, spec))
            except ValueError as e:
                raise ReportInputError(str(e)) from None
        self.hist_metrics = batch_figures.HISTOGRAM_METRICS
        if args.histogram_metrics:
            self.hist_metrics = [m for m in args.histogram_metrics.split(",") if m]
            allowed = self.data.metric_columns
            for m in self.hist_metrics:
                if m not in allowed:
                    raise ReportInputError(f"--histogram-metrics: no metric '{m}' in /summary; "
                                           f"allowed: {', '.join(allowed)}")

    def draw(self, f, args, out, formats):
        data = self.data
        written = batch_figures.tradeoff_figure(data, out, formats)
        claims = claims_figures.is_claims_study(f) or pipeline_figures.is_pipeline_study(f)
        # A claims (pipeline) file's parameters are the scene and the test (the link, contact and noise level):
        # its own figures replace the default heat maps.
        for metric, px, py in (self.heatmaps or ([] if claims else batch_figures.default_heatmaps(data))):
            written += batch_figures.heatmap_figure(data, metric, px, py, out, formats)
        if args.histograms == "on" or (args.histograms == "auto" and batch_figures.histograms_wanted(data)):
            written += batch_figures.histogram_figure(data, self.hist_metrics, out, formats)
        written += sweep_figures.sweep_figures(data, out, formats)
        written += detection_figures.roc_figure(data, out, formats, args.roc_x)
        if integrator_figures.is_integrator_study(f):
            written += integrator_figures.integrator_figure(f, out, formats)
        if claims_figures.is_claims_study(f):
            written += claims_figures.claims_figures(f, out, formats)
        if pipeline_figures.is_pipeline_study(f):
            written += pipeline_figures.pipeline_figures(f, out, formats)
        return written


def animation_runs(f, args, names):
    """The RunSeries to animate (--animate), checked before anything is written."""
    if args.animate is None:
        return []
    if not (0 < args.animate_speed <= 10):
        raise ReportInputError(f"--animate-speed: {args.animate_speed:g} is out of range; allowed: (0, 10]")
    if not (2 <= args.animate_fps <= 60):
        raise ReportInputError(f"--animate-fps: {args.animate_fps} is out of range; allowed: 2..60")
    animation.ffmpeg_path()
    wanted = [w for w in args.animate.split(",") if w] or few_runs(names, args, "--animate")
    return [run_with_series(f, args, w, "--animate") for w in wanted]


def few_runs(names, args, option):
    """`names`, unless there are more than MAX_AUTO_RUN_FIGURES of them and --runs did not choose them."""
    if len(names) > MAX_AUTO_RUN_FIGURES and args.runs is None:
        raise ReportInputError(f"{option}: {len(names)} runs in {args.file}; allowed: at most "
                               f"{MAX_AUTO_RUN_FIGURES}, or the runs chosen with --runs")
    return names


def run_with_series(f, args, name, option):
    """The RunSeries of run `name`, which must exist and have time series."""
    if name not in run_names(f):
        raise ReportInputError(f"{option}: no run '{name}' in {args.file}; allowed: {', '.join(run_names(f))}")
    g = RunView(f, name)  # either layout: run attributes, or a batch's /parameters row (docs/schema.md)
    check_run(args.file, name, g)
    if "t" not in g or g["t"].shape[0] < 2:
        raise ReportInputError(f"{option}: run '{name}' has no time series (lwr-batch --save summary?); "
                               "allowed: a run with per-tick datasets")
    return RunSeries(args.file, name, g)


def runs_to_draw(f, args, names):
    """The runs (RunSeries) whose figures are drawn; reading them checks their mode names
    before anything is written."""
    runs = [(n, RunView(f, n)) for n in names]
    for n, g in runs:
        check_run(args.file, n, g)
    with_series = [(n, g) for n, g in runs if "t" in g and g["t"].shape[0] > 0]
    wanted = args.run_figures == "all" or (args.run_figures == "auto" and (
        args.runs is not None or len(runs) <= MAX_AUTO_RUN_FIGURES))
    if with_series and not wanted and args.run_figures == "auto":
        print(f"lwr-report: {len(runs)} runs: no per-run figures (--run-figures all or --runs to draw them)")
    return [RunSeries(args.file, n, g) for n, g in with_series] if wanted else []


def draw_runs(series, arm, out, formats):
    """The per-run figures and, for several runs, the comparison."""
    if not series:
        return
    for s in series:
        run_figures(s, arm, out, formats)
    if len(series) > 1:
        comparison_figure([(s.name, s.g) for s in series], out, formats)


def report(args):
    f = open_file(args.file)
    names = selected_runs(f, args)
    formats = selected_formats(args)
    plan = AnalysisPlan(f, args)
    series = runs_to_draw(f, args, names)
    if args.robot is not None and args.model != DEFAULT_MODEL:
        raise ReportInputError("--robot and --model both name the robot; allowed: one of them")
    animated = animation_runs(f, args, names)
    shown = [run_with_series(f, args, n, "--viewer") for n in few_runs(names, args, "--viewer")] if args.viewer else []
    template = viewer.page_template() if args.viewer else None
    arm = (UrdfArm.from_disk(args.robot) if args.robot is not None else Arm(args.model)) if series else None
    out = args.out or (os.path.splitext(args.file)[0] + "_figures")
    with Staging(out) as tmp:
        draw_runs(series, arm, tmp, formats)
        written = plan.draw(f, args, tmp, formats) if plan.on else []
        for s in animated:
            written += animation.animate_run(s, tmp, args.animate_fps, args.animate_speed)[0]
        if shown:
            written.append(viewer.write_viewer(shown, template, tmp, args.file))
        has_csv = write_summary_csv(f, tmp)
    print(f"lwr-report: wrote figures for {len(series)} run(s)"
          + (f", {len(written)} analysis figure(s)" if plan.on else "")
          + (f", animations of {len(animated)} run(s)" if animated else "")
          + (", run.html" if shown else "")
          + (", summary.csv" if has_csv else "") + f" to {out}")
    for w in written:
        print(f"  {w}")


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        report(args)
    except ReportInputError as e:
        print(f"lwr-report: {e}", file=sys.stderr)
        return 2
    except ReportWriteError as e:
        print(f"lwr-report: {e}", file=sys.stderr)
        return 1
    return 0
