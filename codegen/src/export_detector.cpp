#include "cgpip/codegen/export_detector.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cgpip/codegen/frame_timing.hpp"
#include "cgpip/codegen/graph_svg.hpp"
#include "cgpip/codegen/overlay.hpp"
#include "cgpip/codegen/report_html.hpp"
#include "cgpip/datasets/demo_scenes.hpp"
#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/island/evaluator.hpp"
#include "cgpip/json_input/bounded_json.hpp"
#include "markup.hpp"
#include "program_listing.hpp"
#include "thumbnails.hpp"

namespace cgpip::codegen {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string count(int n, const std::string& noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::string scores_line(const DetectorScores& s, FitnessType type) {
  if (type == FitnessType::mae)
    return "training mean absolute error " + num(s.training.mean_abs_error) +
           (s.validation ? ", validation " + num(s.validation->mean_abs_error) : std::string());
  return "training fitness " + num(s.training.fitness) + " (MCC " + num(s.training.mcc()) + ")" +
         (s.validation ? ", validation MCC " + num(s.validation->mcc()) : std::string());
}

// The aggregate that the detector's search optimised, as write_report records it in best.json's meta. The meta
// is the shared file's free-form part, so anything but a known name is refused, naming what it holds.
MccAggregate trained_aggregate(const ExportOptions& r, FitnessType type) {
  const auto it = r.meta.find("fitness_aggregate");
  if (type != FitnessType::mcc || it == r.meta.end()) return MccAggregate::pooled;
  const std::optional<MccAggregate> a = it->is_string() ? parse_mcc_aggregate(it->get<std::string>()) : std::nullopt;
  if (!a)
    throw std::invalid_argument(r.source + ": meta.fitness_aggregate is " + shown(*it) +
                                ", not \"pooled\", \"per-image\" or \"ap50\"");
  return *a;
}

std::string default_name(const ExportOptions& r) {
  if (!r.name.empty()) return r.name;
  if (r.dataset && !r.dataset->name.empty()) return r.dataset->name;
  if (const auto it = r.meta.find("dataset"); it != r.meta.end() && it->is_string()) return it->get<std::string>();
  return "Evolved";
}

// Refuses, naming why, a dataset that cannot score what is exported: no training images, targets of the other kind
// than `what` (e.g. "a vote of detectors") needs, or another plane count than `reader` (e.g. "the members read").
void check_export_dataset(const Dataset& data, const std::string& source, FitnessType type, int planes,
                          const std::string& what, const std::string& reader) {
  if (data.train.empty()) throw std::invalid_argument("the dataset has no training images");
  if ((type == FitnessType::mcc) != (data.kind == TargetKind::mask))
    throw std::invalid_argument(source + ": " + what + " needs a dataset with " +
                                (type == FitnessType::mcc ? "masks/" : "targets/"));
  if (static_cast<int>(data.plane_count()) != planes)
    throw std::invalid_argument(source + ": " + reader + " " + std::to_string(planes) +
                                " planes, the dataset's images give " + std::to_string(data.plane_count()));
}

const Sample* sample_to_show(const Dataset* d) {
  if (!d) return nullptr;
  if (!d->validation.empty()) return &d->validation.front();
  return d->train.empty() ? nullptr : &d->train.front();
}

// The time per frame of a detector's programs, pruned and not: one program, or a vote's members, whose planes its
// class makes once and whose program times add up.
std::vector<ReportTiming> measure_times(const std::vector<Phenotype>& pruned, const std::vector<Phenotype>& unpruned,
                                        const Sample* sample, double seconds, std::string& note) {
  std::vector<cv::Size> sizes;
  if (sample) sizes.push_back(sample->frame.size());
  for (const cv::Size s : {cv::Size(320, 240), cv::Size(640, 480)})
    if (std::find(sizes.begin(), sizes.end(), s) == sizes.end()) sizes.push_back(s);
  std::vector<ReportTiming> out;
  const int planes = pruned.front().input_count;
  const bool colour = planes == 7;
  if (!colour && !sample) {
    note = "No timing: the program reads " + std::to_string(planes) + " planes and no sample images were given.";
    return out;
  }
  cv::Mat frame;
  if (colour) frame = sample ? sample->frame : render_demo_scene(0, DemoSceneOptions{.size = {640, 480}}).frame;
  // When pruning removed nothing, both columns are one measurement.
  const bool same = std::equal(pruned.begin(), pruned.end(), unpruned.begin(), unpruned.end(),
                               [](const Phenotype& a, const Phenotype& b) { return a.key == b.key; });
  std::vector<const Phenotype*> programs;
  for (const Phenotype& p : pruned) programs.push_back(&p);
  if (!same)
    for (const Phenotype& p : unpruned) programs.push_back(&p);
  const auto added = [](std::span<const FrameTiming> t) {
    FrameTiming sum = t.front();
    sum.program_ms = 0;
    for (const FrameTiming& m : t) sum.program_ms += m.program_ms;
    return sum;
  };
  for (const cv::Size s : sizes) {
    const std::vector<FrameTiming> t = colour ? time_per_frame(programs, frame, s, seconds)
                                              : time_per_frame_on_planes(programs, sample->planes, s, seconds);
    const std::span<const FrameTiming> all(t);
    out.push_back(
        {added(all.first(pruned.size())), added(same ? all.first(pruned.size()) : all.last(unpruned.size()))});
  }
  note = std::string("Median over repeated runs on one core, measured by `cgpip export` on ") +
         (sample ? "the sample image " + sample->name + " (resized)" : "a demo scene") +
         ". The program time runs the same cgpip::ops calls as the generated code, in its order, plus the "
         "endpoint that makes the mask" +
         (pruned.size() > 1 ? ", for every member of the vote, added up (the vote itself adds one pass over the masks)"
                            : "") +
         "; 'planes' converts the frame to all 7 planes (the generated apply() converts only the planes it reads). "
         "bench_export measures the compiled generated code.";
  return out;
}

ScoreSummary score_summary(const Scores& s, FitnessType type) {
  ScoreSummary out;
  out.fitness = s.fitness;
  if (type == FitnessType::mcc)
    out.mcc = s.mcc();
  else
    out.mean_abs_error = s.mean_abs_error;
  return out;
}

std::optional<ExportScores> export_scores(const std::optional<DetectorScores>& d, FitnessType type) {
  if (!d) return std::nullopt;
  ExportScores out;
  out.training = score_summary(d->training, type);
  if (d->validation) out.validation = score_summary(*d->validation, type);
  return out;
}

std::string relative_name(const fs::path& file) { return file.filename().string(); }

// What every export's manifest says of its files, its target and its instances; the endpoint, the graph, the vote
// and the scores are the caller's.
ExportManifest manifest_of(const GeneratedCode& code, const ExportOptions& r, const fs::path& detector_file) {
  ExportManifest m;
  m.class_name = code.class_name;
  m.target = r.target;
  m.files.header = code.header().name;
  m.files.source = code.source().name;
  m.files.runtime = code.runtime().name;
  m.files.detector = relative_name(detector_file);
  if (r.report) m.files.report = "report.html";
  // Only the plain target is compiled into a plugin; its wrapper reads the endpoint's constants (kThreshold,
  // kBlockRadius, kOffset, kInverse) or a vote's kQuorum, the shape of this version of the ABI.
  if (r.target == ExportTarget::plain) m.plugin_abi_version = kPluginAbiVersion;
  m.instances = r.instances;
  if (const GeneratedFile* f = code.instances_runtime()) m.files.instances = f->name;
  if (r.target == ExportTarget::rfmodule) {
    RfModuleFileNames names = rfmodule_file_names(code.class_name);
    m.files.module = std::move(names.module);
    m.files.main = std::move(names.main);
    m.files.cmake = std::move(names.cmake);
  }
  return m;
}

}  // namespace

ExportSummary export_detector(const ExportRequest& r, const fs::path& out_dir) {
  if (const std::string problem = validate(r.detector.genome); !problem.empty())
    throw std::invalid_argument(r.source + ": " + problem);
  if (r.instances && !r.detector.binary())
    throw std::invalid_argument(r.source + ": instances need a detector that makes masks (mcc), not a filter (" +
                                std::string(to_string(r.detector.fitness_type)) + ")");
  // A manifest left by an earlier export into this folder would describe files this one may not write.
  std::error_code stale;
  fs::remove(out_dir / kExportManifestName, stale);
  ExportSummary s;
  s.detector = r.detector;
  s.trained_aggregate = trained_aggregate(r, r.detector.fitness_type);
  const FitnessType type = r.detector.fitness_type;
  const Dataset* data = r.dataset;
  if (data)
    check_export_dataset(*data, r.source, type, r.detector.genome.input_count,
                         "a " + std::string(to_string(type)) + " genome", "the genome reads");

  Detector& exported = s.detector;
  const Phenotype unpruned = decode(r.detector.genome);
  if (data) {
    s.before = score_detector(unpruned, type, data->train, data->validation);
    if (const auto it = r.meta.find("training_fitness");
        it != r.meta.end() && it->is_number() && it->get<double>() != s.before->training.fitness)
      s.notes.push_back("The training fitness on these images is " + num(s.before->training.fitness, "%.17g") +
                        ", best.json says " + num(it->get<double>(), "%.17g") +
                        ": the images differ from the ones it was trained on.");
    if (r.prune) {
      // Pruned by the fitness its search optimised, and, when that is not the pooled MCC, by the pooled MCC too:
      // no change may worsen either what the detector was chosen for or the scores this export reports.
      Evaluator evaluator(data->train, type, EvaluatorOptions{.aggregate = s.trained_aggregate});
      std::optional<Evaluator> pooled;
      if (s.trained_aggregate != MccAggregate::pooled) pooled.emplace(data->train, type, EvaluatorOptions{});
      s.pruning = prune(r.detector.genome, evaluator, pooled ? &*pooled : nullptr);
      exported.genome = s.pruning->genome;
    } else {
      s.notes.push_back("Not pruned (--no-prune).");
    }
    s.after = score_detector(decode(exported.genome), type, data->train, data->validation);
    // Pruning keeps |MCC| but may flip its sign; the polarity of the exported program is its own.
    exported.inverted = s.after->inverted;
  } else {
    s.notes.push_back("No dataset: not pruned, no scores, no thumbnails; the polarity (" +
                      std::string(exported.inverted ? "inverted" : "not inverted") + ") is the one " +
                      fs::path(r.source).filename().string() + " records.");
  }
  const Phenotype program = decode(exported.genome);
  s.active_nodes = static_cast<int>(program.active_nodes.size());
  s.operations = static_cast<int>(program.ops.size());

  EmitOptions emit;
  emit.name = default_name(r);
  emit.binary = exported.binary();
  emit.inverted = exported.inverted;
  emit.instances = r.instances;
  emit.description.push_back(
      "From " + fs::path(r.source).filename().string() + (data ? ", trained on " + data->name : std::string()) + "; " +
      count(s.active_nodes, "active node") + " of " + std::to_string(r.detector.genome.graph_length()) + ", " +
      count(s.operations, "operation") + ".");
  if (s.pruning)
    emit.description.push_back("Pruned from " + count(s.pruning->active_before, "active node") + " (" +
                               count(s.pruning->operations_before, "operation") + "); training fitness (" +
                               pruning_fitness_name(s) + ") " + num(s.pruning->fitness_before) + " before, " +
                               num(s.pruning->fitness_after) + " after.");
  if (s.after) emit.description.push_back("Scores: " + scores_line(*s.after, type) + ".");
  const GeneratedCode code = emit_filter(program, emit, r.target);
  s.class_name = code.class_name;
  write_generated(code, out_dir);
  for (const GeneratedFile& f : code.files) s.files.push_back(out_dir / f.name);

  json meta = r.meta.is_object() ? r.meta : json::object();
  meta["exported_from"] = r.source;
  if (s.pruning) {
    // best.json's training_fitness is the pooled one (scores_of), whatever the search optimised.
    meta["training_fitness"] = s.after->training.fitness;
    meta["pruning"] = {{"fitness", pruning_fitness_name(s)},
                       {"active_nodes_before", s.pruning->active_before},
                       {"active_nodes_after", s.pruning->active_after},
                       {"operations_before", s.pruning->operations_before},
                       {"operations_after", s.pruning->operations_after},
                       {"fitness_before", s.pruning->fitness_before},
                       {"fitness_after", s.pruning->fitness_after}};
  } else {
    meta["pruning"] = nullptr;
  }
  const fs::path detector_file = out_dir / "pruned.json";
  save_detector(detector_file, exported, meta);
  s.files.push_back(detector_file);

  const Sample* sample = sample_to_show(data);
  GraphSvg graph;
  if (r.graph) {
    GraphOptions g;
    g.binary = emit.binary;
    g.inverted = exported.inverted;
    graph = draw_graph(program, sample ? sample->planes : std::vector<cv::Mat>{}, g);
    if (!graph.svg.empty()) {
      write_text(out_dir / "graph.svg", graph.svg);
      s.files.push_back(out_dir / "graph.svg");
    } else {
      s.notes.push_back("No graph.svg: " + graph.problem);
    }
  }

  if (r.report) {
    ReportData d;
    d.class_name = code.class_name;
    d.source = r.source;
    if (data) d.dataset = data->name + " (" + data->root.string() + ")";
    d.type = type;
    d.threshold = program.threshold;
    d.endpoint = program.endpoint;
    d.inverted = exported.inverted;
    d.instances = r.instances;
    d.pruning = s.pruning;
    d.before = s.before;
    d.after = s.after;
    d.active_nodes = s.active_nodes;
    d.operations = s.operations;
    if (r.timing_seconds > 0) d.timings = measure_times({program}, {unpruned}, sample, r.timing_seconds, d.timing_note);
    d.svg = graph.svg;
    d.svg_problem = r.graph ? graph.problem : "not drawn (--no-graph)";
    if (data) {
      const auto& shown = data->validation.empty() ? data->train : data->validation;
      for (std::size_t i = 0; i < shown.size() && i < 12; ++i) {
        const cv::Mat out = run_program(program, shown[i].planes);
        const cv::Mat result = detector_result(exported, out);
        const cv::Mat picture = emit.binary ? detection_overlay(shown[i].frame, result) : result;
        // Which of the new images the detector fails on is what its user wants to see first.
        const std::string caption =
            emit.binary && !shown[i].target.empty()
                ? shown[i].name + " · MCC " + num(confusion_of_masks(result, shown[i].target).mcc())
                : shown[i].name;
        d.overlays.emplace_back(caption, scaled_to_width(picture, std::min(320, picture.cols)));
      }
    }
    d.code = {{code.header().name, code.header().text}, {code.source().name, code.source().text}};
    d.notes = s.notes;
    d.front_svg = r.front_svg;
    d.front_note = r.front_note;
    write_text(out_dir / "report.html", report_html(d));
    s.files.push_back(out_dir / "report.html");
  }

  // Last, so that a folder with a manifest holds every file it names.
  ExportManifest& m = s.manifest;
  m = manifest_of(code, r, detector_file);
  if (r.graph && !graph.svg.empty()) m.files.graph = "graph.svg";
  if (exported.binary()) m.endpoint = exported.genome.endpoint;
  m.before = export_scores(s.before, type);
  m.after = export_scores(s.after, type);
  save_manifest(out_dir, m);
  s.files.push_back(out_dir / kExportManifestName);
  return s;
}

VoteExportSummary export_vote(const VoteExportRequest& r, const fs::path& out_dir) {
  if (const std::string problem = validate(r.vote); !problem.empty())
    throw std::invalid_argument(r.source + ": " + problem);
  if (r.vote.single()) throw std::invalid_argument(r.source + ": a vote of one member is exported as its detector");
  std::error_code stale;
  fs::remove(out_dir / kExportManifestName, stale);
  VoteExportSummary s;
  s.vote = r.vote;
  const MccAggregate aggregate = trained_aggregate(r, FitnessType::mcc);
  const Dataset* data = r.dataset;
  const int planes = r.vote.members.front().genome.input_count;
  if (data) check_export_dataset(*data, r.source, FitnessType::mcc, planes, "a vote of detectors", "the members read");
  const std::vector<Phenotype> unpruned = decode(r.vote);
  for (const Phenotype& p : unpruned) s.operations_before += static_cast<int>(p.ops.size());
  if (data) {
    s.before = score_vote(r.vote, data->train, data->validation);
    if (r.prune) {
      Evaluator evaluator(data->train, FitnessType::mcc, EvaluatorOptions{.aggregate = aggregate});
      std::optional<Evaluator> pooled;
      if (aggregate != MccAggregate::pooled) pooled.emplace(data->train, FitnessType::mcc, EvaluatorOptions{});
      for (Detector& m : s.vote.members) {
        s.pruning.push_back(prune(m.genome, evaluator, pooled ? &*pooled : nullptr));
        m.genome = s.pruning.back().genome;
      }
    } else {
      s.notes.push_back("Not pruned (--no-prune).");
    }
    // Pruning keeps |MCC| but may flip its sign; each member's polarity is its pruned program's own.
    for (Detector& m : s.vote.members) {
      const DetectorScores alone = score_detector(decode(m.genome), FitnessType::mcc, data->train, data->validation);
      m.inverted = alone.inverted;
      s.member_scores.push_back(alone);
    }
    s.after = score_vote(s.vote, data->train, data->validation);
    // Each member's pruning keeps that member's training fitness, not the vote's, which may move a little.
    if (!s.pruning.empty() && s.after->training.fitness != s.before->training.fitness)
      s.notes.push_back("Pruning kept each member's training fitness; the vote's moved from " +
                        num(s.before->training.fitness) + " to " + num(s.after->training.fitness) + ".");
  } else {
    s.member_scores.resize(s.vote.members.size());
    s.notes.push_back("No dataset: not pruned, no scores, no thumbnails; the members' polarities are the ones " +
                      fs::path(r.source).filename().string() + " records.");
  }
  const std::vector<Phenotype> programs = decode(s.vote);
  for (const Phenotype& p : programs) s.operations += static_cast<int>(p.ops.size());

  EmitOptions emit;
  emit.name = default_name(r);
  emit.instances = r.instances;
  emit.description.push_back("From " + fs::path(r.source).filename().string() +
                             (data ? ", trained on " + data->name : std::string()) + "; " +
                             count(s.operations, "operation") + " in all.");
  if (!s.pruning.empty()) emit.description.push_back("Pruned from " + count(s.operations_before, "operation") + ".");
  if (s.after) emit.description.push_back("Scores: " + scores_line(*s.after, FitnessType::mcc) + ".");
  std::vector<VoteMemberCode> members;
  for (std::size_t i = 0; i < programs.size(); ++i) members.push_back({&programs[i], s.vote.members[i].inverted});
  const GeneratedCode code = emit_vote(members, s.vote.quorum, emit, r.target);
  s.class_name = code.class_name;
  write_generated(code, out_dir);
  for (const GeneratedFile& f : code.files) s.files.push_back(out_dir / f.name);

  json meta = r.meta.is_object() ? r.meta : json::object();
  meta["exported_from"] = r.source;
  if (s.after) meta["training_fitness"] = s.after->training.fitness;
  meta["pruning"] =
      s.pruning.empty()
          ? json(nullptr)
          : json{{"fitness",
                  aggregate == MccAggregate::ap50 ? std::string("AP50") : std::string(to_string(aggregate)) + " MCC"},
                 {"operations_before", s.operations_before},
                 {"operations_after", s.operations}};
  const fs::path detector_file = out_dir / "pruned.json";
  save_vote(detector_file, s.vote, meta);
  s.files.push_back(detector_file);

  const Sample* sample = sample_to_show(data);
  ReportData d;
  d.class_name = code.class_name;
  d.source = r.source;
  if (data) d.dataset = data->name + " (" + data->root.string() + ")";
  d.type = FitnessType::mcc;
  d.instances = r.instances;
  d.before = s.before;
  d.after = s.after;
  d.operations = s.operations;
  d.quorum = s.vote.quorum;
  // The members' graphs are drawn for the report only: a vote's export has no one graph.svg.
  for (std::size_t i = 0; i < programs.size() && r.report; ++i) {
    ReportData::Member m;
    const Phenotype& p = programs[i];
    m.endpoint = endpoint_label(p.endpoint, num(p.threshold, "%.17g"), s.vote.members[i].inverted);
    m.scores = s.member_scores[i];
    m.operations = static_cast<int>(p.ops.size());
    if (r.graph) {
      GraphOptions g;
      g.inverted = s.vote.members[i].inverted;
      const GraphSvg graph = draw_graph(p, sample ? sample->planes : std::vector<cv::Mat>{}, g);
      m.svg = graph.svg;
      m.svg_problem = graph.problem;
    } else {
      m.svg_problem = "not drawn (--no-graph)";
    }
    d.members.push_back(std::move(m));
  }
  if (r.report) {
    if (r.timing_seconds > 0) d.timings = measure_times(programs, unpruned, sample, r.timing_seconds, d.timing_note);
    if (data) {
      const auto& shown = data->validation.empty() ? data->train : data->validation;
      for (std::size_t i = 0; i < shown.size() && i < 12; ++i) {
        const cv::Mat mask = vote_result(s.vote, programs, shown[i].planes);
        const std::string caption =
            shown[i].target.empty() ? shown[i].name
                                    : shown[i].name + " · MCC " + num(confusion_of_masks(mask, shown[i].target).mcc());
        const cv::Mat picture = detection_overlay(shown[i].frame, mask);
        d.overlays.emplace_back(caption, scaled_to_width(picture, std::min(320, picture.cols)));
      }
    }
    d.code = {{code.header().name, code.header().text}, {code.source().name, code.source().text}};
    d.notes = s.notes;
    write_text(out_dir / "report.html", report_html(d));
    s.files.push_back(out_dir / "report.html");
  }

  ExportManifest& m = s.manifest;
  m = manifest_of(code, r, detector_file);
  m.vote = ManifestVote{static_cast<int>(s.vote.members.size()), s.vote.quorum};
  m.before = export_scores(s.before, FitnessType::mcc);
  m.after = export_scores(s.after, FitnessType::mcc);
  save_manifest(out_dir, m);
  s.files.push_back(out_dir / kExportManifestName);
  return s;
}

std::string describe(const VoteExportSummary& s, const fs::path& out_dir) {
  std::ostringstream o;
  o << "exported " << s.class_name << ", a vote of " << s.vote.members.size() << " detectors (a pixel is the object "
    << "where at least " << s.vote.quorum << " mark it), to " << out_dir.string() << ":";
  for (const fs::path& f : s.files) o << " " << f.filename().string();
  o << "\n";
  if (!s.pruning.empty())
    o << "pruning: " << s.operations_before << " -> " << s.operations << " operations in all\n";
  else
    o << "not pruned: " << s.operations << " operations in all\n";
  if (s.after) o << "scores: " << scores_line(*s.after, FitnessType::mcc) << "\n";
  for (std::size_t i = 0; i < s.member_scores.size(); ++i)
    if (s.member_scores[i])
      o << "member " << i + 1 << " alone: " << scores_line(*s.member_scores[i], FitnessType::mcc) << "\n";
  if (s.manifest.instances)
    o << "instances: " << s.class_name << " also labels the objects of its mask ("
      << instances_label(*s.manifest.instances) << ")\n";
  for (const std::string& n : s.notes) o << "note: " << n << "\n";
  return o.str();
}

std::string pruning_fitness_name(const ExportSummary& s) {
  if (s.detector.fitness_type == FitnessType::mae) return "mean absolute error";
  return s.trained_aggregate == MccAggregate::ap50 ? "AP50" : std::string(to_string(s.trained_aggregate)) + " MCC";
}

std::string describe(const ExportSummary& s, const fs::path& out_dir) {
  std::ostringstream o;
  o << "exported " << s.class_name << " to " << out_dir.string() << ":";
  for (const fs::path& f : s.files) o << " " << f.filename().string();
  o << "\n";
  if (s.pruning) {
    int by[3] = {0, 0, 0};
    for (const PruneStep& step : s.pruning->steps) ++by[static_cast<int>(step.replacement)];
    // Active nodes count pass-through NOPs too; the operations are what the exported code runs.
    o << "pruning: " << s.pruning->active_before << " -> " << s.pruning->active_after << " active nodes, "
      << s.pruning->operations_before << " -> " << s.pruning->operations_after << " operations (" << by[0] << " NOP, "
      << by[1] << " black, " << by[2] << " white of " << s.pruning->tried << " nodes tried); training fitness ("
      << pruning_fitness_name(s) << ") " << num(s.pruning->fitness_before) << " -> " << num(s.pruning->fitness_after)
      << "\n";
  } else
    o << "not pruned: " << s.active_nodes << " active nodes, " << s.operations << " operations\n";
  if (s.after)
    o << "scores: " << scores_line(*s.after, s.detector.fitness_type) << (s.detector.inverted ? " (inverted)" : "")
      << "\n";
  if (s.manifest.instances)
    o << "instances: " << s.class_name << " also labels the objects of its mask ("
      << instances_label(*s.manifest.instances) << "), as cgpip apply --instances "
      << instances::to_string(*s.manifest.instances) << " does\n";
  for (const std::string& n : s.notes) o << "note: " << n << "\n";
  return o.str();
}

}  // namespace cgpip::codegen
