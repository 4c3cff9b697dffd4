// omnisim: simulation-in-the-loop testbed for omnidirectional robot vision.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <string>

#include "cli.h"
#include "omnisim/config/input_error.h"
#include "omnisim/pipelines/pipelines.h"
#include "omnisim/runner/outputs.h"
#include "omnisim/runner/registry.h"
#ifdef OMNISIM_WITH_PYTHON
#include "omnisim/python/embedded.h"
#endif

namespace {

using omnisim::cli::Args;

struct Command {
  int (*run)(const Args&);
  const char* summary;
  const char* usage;
};

const std::map<std::string, Command>& Commands() {
  static const std::map<std::string, Command> commands = {
      {"project",
       {omnisim::cli::RunProject, "pixel where a camera images a 3D point",
        "usage: omnisim project CAMERA.yaml X Y Z\n"
        "       omnisim project CAMERA.yaml -      (points 'X Y Z' from stdin, one per line)\n"
        "\n"
        "Prints 'u v' (pixels, OpenCV convention: (0, 0) is the centre of the top-left pixel)\n"
        "for a point (X, Y, Z) in the camera's sensor frame, metres (docs/cameras.md).\n"
        "Exits 3 with 'not visible' when the camera does not image the point. With '-', prints\n"
        "one line per input line: 'u v', or 'none' for a point that is not imaged; exit 0.\n"
        "Exit 2 for a bad camera file or argument.\n"}},
      {"unproject",
       {omnisim::cli::RunUnproject, "ray along which a camera sees through a pixel",
        "usage: omnisim unproject CAMERA.yaml U V\n"
        "       omnisim unproject CAMERA.yaml -    (pixels 'U V' from stdin, one per line)\n"
        "\n"
        "Prints 'ox oy oz dx dy dz': the ray's origin (metres) and unit direction in the\n"
        "sensor frame. Central models start the ray at the viewpoint (0, 0, 0); the conical\n"
        "mirror starts it at the reflection point on the mirror. Exits 3 with 'no ray' when\n"
        "the pixel sees nothing (outside the rim, blind zone, outside the image). With '-',\n"
        "prints one line per input line, 'none' for such pixels; exit 0.\n"}},
      {"camera",
       {omnisim::cli::RunCamera, "draw what a camera model sees of a reference grid",
        "usage: omnisim camera CAMERA.yaml --out GRID.png [--azimuth-step DEG] "
        "[--polar-step DEG] [--no-legend]\n"
        "\n"
        "Writes an image of the camera's pixels: lines of constant azimuth around the sensor's\n"
        "+z axis (default every 15 degrees; red is +x, green is +y) and constant polar angle\n"
        "from +z (default every 10 degrees; yellow is 90, the sensor's horizontal plane), the\n"
        "pixels that see nothing (grey) and the blind zone (dark red), with a legend.\n"
        "\n"
        "       omnisim camera import FORMAT FILE --out CAMERA.yaml [--camera cam0]\n"
        "       omnisim camera export CAMERA.yaml FORMAT --out FILE\n"
        "\n"
        "FORMAT: opencv-omnidir (cv::FileStorage YAML: K, D, xi, image_width, image_height),\n"
        "opencv-fisheye (K, D, image size), ocamcalib (calib_results.txt) or kalibr (a camchain\n"
        "YAML: omni, ds or pinhole with radtan, equidistant or none; --camera picks the camera).\n"
        "import writes an omnisim camera file of the toolbox's model (unified, kannala_brandt,\n"
        "scaramuzza, double_sphere). export writes the format's model of any camera: exactly\n"
        "where it can (the hyperbolic mirror is a unified camera), else by a least-squares fit\n"
        "whose RMS and max residual (pixels) are printed and written in the file's comments\n"
        "(docs/cameras.md).\n"}},
      {"calibrate-check",
       {omnisim::cli::RunCalibrateCheck, "calibrate a camera with OpenCV on rendered checkerboards",
        "usage: omnisim calibrate-check CAMERA.yaml [--views N] [--seed S] [--save DIR]\n"
        "\n"
        "Renders a 9x7-square checkerboard (35 mm squares) at N (default 20) seeded poses the\n"
        "camera sees whole, finds its corners with OpenCV and calibrates: cv::omnidir::calibrate\n"
        "for the mirrors and the unified model, cv::fisheye::calibrate for the lenses. Prints the\n"
        "recovered parameters beside the exact ones (or omnisim's own fit) and the RMS\n"
        "reprojection error (docs/cameras.md). --save writes the rendered views.\n"}},
      {"render",
       {omnisim::cli::RunRender, "render what a scene's camera sees, with ground truth",
        "usage: omnisim render SCENE.yaml --camera NAME --out IMAGE.png [--time T]\n"
        "                      [--ids IDS.png] [--legend IDS.json] [--depth DEPTH.exr|.tiff]\n"
        "                      [--supersampling S] [--seed N] [--no-paint-filter] [--shadows]\n"
        "                      [--daylight] [--reflections] [--verbose]\n"
        "\n"
        "Renders one frame of the scene (docs/scenes.md) through the camera NAME and writes the\n"
        "8-bit colour image. --ids writes a 16-bit PNG of object ids (0 = nothing), --legend\n"
        "the JSON list of ids and object names, --depth a 32-bit float image of the distance\n"
        "along each pixel's ray, metres (0 where the camera has no ray, inf where the ray hits\n"
        "nothing). --time selects the time (s, >= 0; static scenes look the same at every time,\n"
        "the time still varies the sensor noise), --supersampling the rays per pixel and axis\n"
        "(default 2), --seed the noise seed (default 1), --no-paint-filter rasterises the floor's\n"
        "paint unfiltered (thin far lines break into dashes; for comparisons), --shadows draws the\n"
        "moving bodies' shadows on the floor, --daylight the daylight through the world's windows\n"
        "(its illumination.daylight), --reflections its lamps mirrored in its glass (its\n"
        "reflections:). --verbose prints the OpenGL renderer\n"
        "(llvmpipe on a CPU) and the quality settings. docs/rendering.md has the details.\n"
        "Exit 2 for a bad scene, camera file or argument; outputs are written whole or not.\n"}},
      {"run",
       {omnisim::cli::RunRun, "run a scenario: the closed loop, ground truth and metrics",
        "usage: omnisim run SCENARIO.yaml|NAME [--out DIR] [--seed N] [--duration S]\n"
        "                   [--no-progress]\n"
        "\n"
        "Runs a scenario (docs/scenarios.md): a file, or NAME for scenarios/NAME.yaml under the\n"
        "data root ($OMNISIM_DATA_DIR, else the source tree; `omnisim list` names them). Writes\n"
        "DIR (default out/NAME) whole or not at all: truth.csv, estimates.csv, scored.csv,\n"
        "metrics.json, world.json (the map omnisim report draws the paths over) and, when the\n"
        "scenario asks, frames/. DIR must be absent,\n"
        "empty or a previous run's output. --seed and --duration override the scenario's.\n"
        "Prints a summary table; shows a progress bar on stderr when it is a terminal and the\n"
        "run takes > 2 s.\n"
        "Exit 0 when the run completes, 1 when an `expect:` threshold is missed, 2 for a bad\n"
        "scenario, camera file, world or argument (nothing is run or written).\n"}},
      {"learn-colours",
       {omnisim::cli::RunLearnColours, "learn colour classes from rendered frames and their ids",
        "usage: omnisim learn-colours FRAMES_DIR [FRAMES_DIR...] --out COLOURS.yaml\n"
        "                             [--camera ROBOT.CAMERA] [--objects msl|vertical_stereo]\n"
        "\n"
        "Learns an HLS box per colour class (goal blue and yellow, ball, robot, carpet, field\n"
        "line, team markers; docs/sun2004_method.md) from the frames a run wrote with\n"
        "`frames: {every: N, ids: true}`: each NAME.png with its NAME_ids.png and the folder's\n"
        "ids.json legend give the labelled pixels. --camera keeps only frames whose file names\n"
        "start with ROBOT.CAMERA. --objects vertical_stereo learns the vertical stereo field's\n"
        "posts (red, green, blue, yellow) and balls instead of the RoboCup objects (default\n"
        "msl). Writes the thresholds file (whole or not at all) that\n"
        "perception `sun2004` reads with `colours:`. Exit 2 for a missing or malformed frames\n"
        "folder, 3 when no class gets a sample.\n"}},
      {"sun2004-calibrate",
       {omnisim::cli::RunSun2004Calibrate, "Sun et al.'s distance calibration from ball frames",
        "usage: omnisim sun2004-calibrate FRAMES_DIR --camera CAMERA.yaml --colours COLOURS.yaml\n"
        "                                 --distances D1,D2,... --nodes N1,N2,...\n"
        "                                 [--height M] [--ball-radius M]\n"
        "\n"
        "The paper's distance calibration (Sec. 3.1, Fig. 6; docs/results/sun2004.md): the\n"
        "frames of FRAMES_DIR in name order show the ball at --distances, cycling (frame i at\n"
        "D[i mod n]; scenarios/sun2004_calibration.yaml makes them). Reads the ball blob's image\n"
        "radius in each, fits radius -> distance on the --nodes distances (mean radius over the\n"
        "frames at each) by the paper's Lagrange polynomial, a monotone cubic and the camera\n"
        "model (the mirror height fitted), and prints each fit's error at the other distances.\n"
        "Exit 2 for bad arguments or files, 3 when the nodes cannot be fitted.\n"}},
      {"stuttgart-calibrate",
       {omnisim::cli::RunStuttgartCalibrate, "RFC Stuttgart: the front camera's pan and tilt from the omni camera",
        "usage: omnisim stuttgart-calibrate SCENARIO.yaml|NAME --out POSE.yaml [--robot NAME]\n"
        "\n"
        "The paper's Sec. III.B (docs/stuttgart_method.md): runs the scenario (e.g.\n"
        "stuttgart_calibration: the ball lying still on the ground at a few places near the\n"
        "robot) with the robot's (default rfc_1) stuttgart_ball perception, pairs every omni\n"
        "frame's ground position of the still ball with the front camera's ray to it, and\n"
        "solves for the front camera's pan (about the robot's z axis) and tilt (about its own x\n"
        "axis). Prints them and the rays' disagreement before and after, and writes POSE.yaml\n"
        "(format omnisim_camera_pose), which a scenario's camera uses as `pose_file:`.\n"
        "Exit 2 for bad arguments or files, 3 when no still ball was seen by both cameras.\n"}},
      {"sun2004-view",
       {omnisim::cli::RunSun2004View, "draw what Sun et al.'s vision sees in omni frames",
        "usage: omnisim sun2004-view FRAME.png [FRAME.png...] --camera CAMERA.yaml\n"
        "                            --colours COLOURS.yaml --out DIR [--height M]\n"
        "                            [--ball-radius M] [--scale S]\n"
        "\n"
        "Runs the Sun 2004 perception (docs/sun2004_method.md) on each frame (the camera's\n"
        "image size; its mirror --height above the floor, default 0.60 m; the ball's radius,\n"
        "default 0.11 m) and writes into DIR: NAME_omni.png, the frame with the detected goals,\n"
        "corner-post bands, ball and robots outlined, NAME_panorama.png, the cylindrical\n"
        "panorama with the blobs boxed (those mended across the seam marked), both drawn by\n"
        "matplotlib at S px a pixel (default 3) from NAME_frame.png, NAME_panorama_raw.png and\n"
        "NAME_detections.json, written beside them; k.csv, the area ratio K of the goals and the ball per frame in the\n"
        "panorama and in the original image, and with several frames k_plot.png (matplotlib,\n"
        "docs/reports.md). Prints K's mean and spread. Exit 2 for a bad file or argument, 4\n"
        "without Python and matplotlib.\n"}},
      {"sweep",
       {omnisim::cli::RunSweep, "run a scenario over a grid or sample of parameters and seeds",
        "usage: omnisim sweep SWEEP.yaml --out DIR [--engine local|parallel|slurm] [--jobs N]\n"
        "                     [--retries N] [--sshloginfile FILE] [--submit] [--max-array-size N]\n"
        "                     [--no-progress]\n"
        "\n"
        "Reads the sweep file (docs/sweeps.md: a base scenario, seeds, axes overriding scenario\n"
        "keys by key path, grid / random / latin_hypercube sampling), writes each job's resolved\n"
        "scenario to DIR/jobs/NNNNN/scenario.yaml and one command per job to DIR/jobs.txt, then\n"
        "runs the jobs: --engine local (default) a pool of --jobs processes (default: the\n"
        "cores), parallel GNU parallel with --joblog DIR/parallel.joblog (--sshloginfile for\n"
        "other hosts), slurm DIR/slurm.sh, an sbatch --array script throttled to --jobs tasks\n"
        "(--submit: sbatch it and wait); a sweep of more jobs than the cluster's MaxArraySize\n"
        "(--max-array-size N, else scontrol show config's, else 1001) gets a script per N jobs,\n"
        "DIR/slurm_001.sh ... A failing job is tried --retries more times (default 2),\n"
        "then reported with its stderr. The same command again resumes: only unfinished or\n"
        "failed jobs run.\n"
        "Exit 0 when every job is done, 3 when some failed, 2 for a bad sweep file.\n"}},
      {"sweep-job",
       {omnisim::cli::RunSweepJob, "run one job of a sweep (the lines of DIR/jobs.txt)",
        "usage: omnisim sweep-job DIR/jobs/NNNNN\n"
        "\n"
        "Runs the job's scenario.yaml into its out/ (whole or not at all), printing into its\n"
        "stdout.txt and stderr.txt; does nothing when out/ is complete already. Exit 0 when the\n"
        "run completed (a missed expect: threshold included), else the run's exit code.\n"}},
      {"merge",
       {omnisim::cli::RunMerge, "tabulate and plot a sweep: sweep.csv, summary.csv (95% intervals), plots/",
        "usage: omnisim merge DIR [--no-wall-clock]\n"
        "\n"
        "Writes DIR/sweep.csv (one row per job: its parameters, status and every metric) and\n"
        "DIR/summary.csv (per cell of the swept parameters, seeds pooled, per metric: count,\n"
        "mean, std, ci95_low, ci95_high (Student's t), min, max). --no-wall-clock leaves out\n"
        "the timing metrics, so that the files are the same bytes whichever engine ran the jobs.\n"
        "Then draws DIR/plots/METRIC__vs__AXIS.png: each chosen metric's cell means with their\n"
        "95% intervals against each swept parameter (the sweep file's plots: [METRIC...], else\n"
        "the scenario's expect: metrics; docs/sweeps.md), with matplotlib (docs/reports.md).\n"}},
      {"report",
       {omnisim::cli::RunReport, "a run's or a sweep's results as one HTML page",
        "usage: omnisim report RUN_DIR|SWEEP_DIR --out REPORT.html\n"
        "\n"
        "Writes one self-contained HTML page (docs/reports.md; images inline, no network needed):\n"
        "for a run folder (omnisim run --out DIR) the scenario, its expect: results, the\n"
        "trajectory over the map, the error over time, sample frames with what the stages found\n"
        "at their times, the seed paper's tables (docs/results/) and the timing; for a merged\n"
        "sweep folder (omnisim merge DIR first) the plots, the summary table and the worst jobs,\n"
        "each linked to its own run page in REPORT_jobs/ beside the page. Drawn by\n"
        "report/omnisim_report.py with matplotlib (Debian's python3-matplotlib; the Python found\n"
        "at configure time, $OMNISIM_PYTHON overrides it). Written whole or not at all.\n"
        "Exit 2 for a folder that is no run or sweep, a missing or corrupt metrics.json or\n"
        "summary.csv; 4 when Python or matplotlib is missing; 5 when --out cannot be written.\n"}},
      {"list",
       {omnisim::cli::RunList, "list the scenarios with their descriptions",
        "usage: omnisim list\n"
        "\n"
        "Prints every scenarios/NAME.yaml under the data root with its one-line description.\n"}},
  };
  return commands;
}

void PrintHelp(std::FILE* out) {
  std::fprintf(out,
               "omnisim: simulation-in-the-loop testbed for omnidirectional robot vision\n\n"
               "usage: omnisim COMMAND [ARGS...]    (omnisim COMMAND --help for details)\n\n"
               "commands:\n");
  for (const auto& [name, command] : Commands()) {
    std::fprintf(out, "  %-18s %s\n", name.c_str(), command.summary);
  }
  std::fprintf(out,
               "\nexit codes: 0 ok, 1 a scenario's expect: threshold missed, 2 bad input (the message\n"
               "            names file, key and rule), 3 no result (e.g. a point the camera does\n"
               "            not see), 4 internal error (e.g. no OpenGL context), 5 the output\n"
               "            could not be written (e.g. a full disk; nothing is left that looks\n"
               "            complete)\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    PrintHelp(argc < 2 ? stderr : stdout);
    return argc < 2 ? omnisim::cli::kBadInput : omnisim::cli::kOk;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("omnisim 0.1.0\n");
    return omnisim::cli::kOk;
  }
  // The seed papers' pipelines join the built-in stages that scenarios can name.
  omnisim::pipelines::AddPipelines(&omnisim::runner::Registry::Default());
#ifdef OMNISIM_WITH_PYTHON
  // `type: python` stages (docs/python.md); the interpreter starts when a scenario names one.
  omnisim::python::AddEmbeddedPythonStages(&omnisim::runner::Registry::Default());
#endif
  const auto it = Commands().find(argv[1]);
  if (it == Commands().end()) {
    std::fprintf(stderr, "omnisim: unknown command '%s'\n\n", argv[1]);
    PrintHelp(stderr);
    return omnisim::cli::kBadInput;
  }
  const Args args(argv + 2, argv + argc);
  if (omnisim::cli::WantsHelp(args)) {
    std::fputs(it->second.usage, stdout);
    return omnisim::cli::kOk;
  }
  return omnisim::cli::RunWithExitCodes(argv[1], it->second.run, args, it->second.usage);
}
