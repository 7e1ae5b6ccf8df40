#include "quality_options.hpp"

#include <CLI/CLI.hpp>

namespace pem::bench {

ParsedOptions parse_quality_options(int argc, char** argv) {
  ParsedOptions parsed;
  QualityOptions& o = parsed.options;
  CLI::App app{
      "Error against time and memory of the PEM renderer's settings and the reference tracer's\n"
      "sample counts on the reference cases, and the PEM renderer's speed-up over the tracer at\n"
      "the balanced preset's error. A case JSON's scene and probe are relative to the folder\n"
      "above reference/, its reference EXR lies beside it. Each point: cold time (fresh session),\n"
      "warm time (the same request again on it), peak RSS increase, relative RMSE and mean\n"
      "LDR-FLIP against the reference. Writes OUT/quality.json and quality.md, with each\n"
      "configuration's worst error and summed time over the Lambert cases and their front;\n"
      "scripts/plot_figures.py draws the figure from quality.json.",
      "bench_quality"};
  app.footer(
      "Sweeps (each also renders the draft, balanced and high presets):\n"
      "  full   lights 1,4,16,64,128,256 x shadow maps 256,512,1024,2048 x filter fast,exact;\n"
      "         tracer at 16,64,256,1024 samples\n"
      "  quick  lights 4,16,64,128 x maps 512,1024, fast; tracer at 16,64,256\n"
      "  small  2 lights, 256 maps, fast; tracer at 4,16: every kind of point in seconds, for\n"
      "         tests and smoke runs\n"
      "\n"
      "--materials: each case with its scene's own materials (the override dropped), against the\n"
      "reference tracer integrating glTF's BRDF at --truth-samples with a seed of its own, written to\n"
      "OUT/truth/; the tracer's points run with both material models (glTF's BRDF and the PEM lobes).\n"
      "\n"
      "--decompose: instead of the sweep, the error decomposition at the balanced and high presets:\n"
      "(a) the preset, (b) the exact PEM filter, (c) ray-traced visibility, (d) both, (e) the\n"
      "reference tracer. Writes OUT/decomposition.json and decomposition.md.\n"
      "\n"
      "Exit codes: 0 success, 64 usage or invalid case, 65 unsupported input, 66 cases or reference\n"
      "missing, 69 GPU failure or timeout, 70 internal error (a Vulkan validation message included),\n"
      "71 out of memory, 74 I/O error.");
  std::string cases = o.cases.string(), out = o.out.string(), sweep = o.sweep.name;
  app.add_option("--cases", cases, "folder of case JSONs")->capture_default_str();
  app.add_option("-o,--out", out, "folder the results are written to")->capture_default_str();
  app.add_option("--sweep", sweep, "which settings to render at (see below)")
      ->check(CLI::IsMember(sweep_names()))
      ->capture_default_str();
  app.add_option("--case", o.only, "keep only the cases of these names");
  app.add_option("--device", o.device, "Vulkan device name substring (default: PEM_DEVICE, else the best device)");
  auto* decompose = app.add_flag("--decompose", o.decompose, "the error decomposition instead of the sweep (see below)");
  app.add_flag("--materials", o.materials, "the scenes' own materials against the glTF tracer (see below)")
      ->excludes(decompose);
  app.add_option("--truth-samples", o.truth_samples, "--materials: the truth's samples per pixel")
      ->check(CLI::Range(2u, 1u << 20))
      ->capture_default_str();
  app.add_option("--samples-visibility", o.decomposition.visibility_samples,
                 "--decompose: rays per light and pixel for (c) and (d)")
      ->check(CLI::Range(1u, 4096u))
      ->capture_default_str();
  app.add_option("--samples-reference", o.decomposition.reference_samples, "--decompose: the tracer's samples for (e)")
      ->check(CLI::Range(1u, 1u << 20))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    parsed.exit_code = app.exit(e);
    return parsed;
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    parsed.exit_code = 64;  // EX_USAGE, as the other commands' usage errors
    return parsed;
  }
  o.cases = cases;
  o.out = out;
  o.sweep = *named_sweep(sweep);
  return parsed;
}

}  // namespace pem::bench
