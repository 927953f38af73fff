#include "cgpip/training/training_report.hpp"

#include <stdexcept>
#include <string>

#include "cgpip/datasets/dataset_writer.hpp"
#include "cgpip/island/search_samples.hpp"

namespace cgpip {

namespace {

// The job's images as a dataset folder inside the results, since they may exist nowhere else on this machine.
Dataset save_job_images(const std::filesystem::path& root, Dataset dataset) {
  DatasetWriter writer(root, {.kind = dataset.kind, .validation = !dataset.validation.empty(), .owned_prefix = ""});
  for (Sample& s : dataset.train) s.image_path = writer.write(DatasetPart::train, s.name, s.frame, s.target);
  for (Sample& s : dataset.validation) s.image_path = writer.write(DatasetPart::validation, s.name, s.frame, s.target);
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
  r.settings.search = settings.search;
  r.fitness = result.fitness;
  r.best = std::move(result.best);
  r.history = std::move(result.history);
  r.islands = std::move(result.islands);
  r.quorum = result.quorum;
  for (std::size_t k = 0; k < result.vote.size(); ++k)
    r.vote.push_back({vote_member_seed(settings.seed, static_cast<int>(k)), std::move(result.vote[k].best),
                      std::move(result.vote[k].history)});
  return r;
}

TrainingReport job_report(const JobResult& job, const std::filesystem::path& images_root) {
  if (!job.best) throw std::runtime_error("job " + std::to_string(job.record.id) + " has no best individual yet");
  Dataset images = save_job_images(images_root, job.dataset);
  TrainingReport r;
  r.best = rescored_job(job, images);
  r.settings.islands = 0;
  r.settings.graph_length = job.settings.graph_length;
  r.settings.seed = job.settings.seed;
  r.settings.stop = job.settings.stop;
  r.settings.search = job.settings.search;
  // The job's islands chose their own caches; summary.json has always shown train's default here.
  r.settings.cache_mb = TrainSettings{}.cache_mb;
  r.fitness = job.settings.fitness;
  r.history = job.history;
  if (job.settings.search.time_objective) r.job_front = front_of_bests(job.front);
  r.dataset = std::move(images);
  return r;
}

JobSnapshot rescored_job(const JobResult& job, const Dataset& images) {
  if (!job.best) throw std::runtime_error("job " + std::to_string(job.record.id) + " has no best individual yet");
  // Scored as the server scored it: on the images it evolved on, and chosen on the held-out ones.
  const SearchSamples search = search_samples(images.train, job.settings.search, job.settings.seed);
  JobCoordinator scorer(search.evolution, images.validation, job.settings.fitness, job.settings.stop, search.selection,
                        job.settings.search.aggregate);
  scorer.resume(job.best->genome, job.progress.evaluations, job.progress.seconds, job.progress.rejected_claims);
  JobSnapshot s = scorer.snapshot();
  s.seconds = job.progress.seconds;
  s.evaluations_at_best = job.best->evaluations;
  s.seconds_at_best = job.best->seconds;
  s.syncs = job.history.size();
  s.stop_reason =
      job.progress.stop_reason.empty() ? std::string(to_string(job.record.state)) : job.progress.stop_reason;
  return s;
}

}  // namespace cgpip
