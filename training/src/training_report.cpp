#include "cgpip/training/training_report.hpp"

#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

namespace cgpip {

namespace {

Dataset save_job_images(const std::filesystem::path& root, Dataset dataset) {
  const std::string targets = dataset.kind == TargetKind::mask ? "masks" : "targets";
  for (auto* part : {&dataset.train, &dataset.validation}) {
    const std::filesystem::path base = part == &dataset.train ? root : root / "validation";
    std::filesystem::create_directories(base / "images");
    std::filesystem::create_directories(base / targets);
    for (Sample& s : *part) {
      s.image_path = base / "images" / (s.name + ".png");
      cv::Mat target = s.target;
      if (dataset.kind == TargetKind::image) s.target.convertTo(target, CV_8U);
      if (!cv::imwrite(s.image_path.string(), s.frame) ||
          !cv::imwrite((base / targets / (s.name + ".png")).string(), target))
        throw std::runtime_error("cannot write the job's image " + s.name + " into " + base.string());
    }
  }
  dataset.root = root;
  return dataset;
}

}  // namespace

TrainingReport training_report(const Dataset& dataset, const TrainSettings& settings, TrainResult result) {
  TrainingReport r;
  r.dataset = dataset;
  r.settings.islands = settings.islands;
  r.settings.graph_length = settings.graph_length;
  r.settings.seed = settings.seed;
  r.settings.stop = settings.stop;
  r.settings.cache_mb = settings.cache_mb;
  r.fitness = result.fitness;
  r.best = std::move(result.best);
  r.history = std::move(result.history);
  r.islands = std::move(result.islands);
  return r;
}

TrainingReport job_report(const JobResult& job, const std::filesystem::path& images_root) {
  if (!job.best) throw std::runtime_error("job " + std::to_string(job.record.id) + " has no best individual yet");
  Dataset images = save_job_images(images_root, job.dataset);
  TrainingReport r;
  r.settings.islands = 0;
  r.settings.graph_length = job.settings.graph_length;
  r.settings.seed = job.settings.seed;
  r.settings.stop = job.settings.stop;
  // The job's islands chose their own caches; summary.json has always shown train's default here.
  r.settings.cache_mb = TrainSettings{}.cache_mb;
  r.fitness = job.settings.fitness;
  JobCoordinator scorer(images.train, images.validation, job.settings.fitness, job.settings.stop);
  scorer.resume(job.best->genome, job.progress.evaluations, job.progress.seconds, job.progress.rejected_claims);
  r.best = scorer.snapshot();
  r.best.seconds = job.progress.seconds;
  r.best.evaluations_at_best = job.best->evaluations;
  r.best.seconds_at_best = job.best->seconds;
  r.best.syncs = job.history.size();
  r.best.stop_reason = job.progress.stop_reason.empty() ? job.record.state : job.progress.stop_reason;
  r.history = job.history;
  r.dataset = std::move(images);
  return r;
}

}  // namespace cgpip
