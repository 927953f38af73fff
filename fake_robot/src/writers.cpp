#include "cgpip/fake_robot/writers.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "cgpip/datasets/dataset_writer.hpp"

namespace cgpip::fake_robot {

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {
// SplitMix64: our own generator, so a seed gives the same samples with any standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double a, double b) { return a + (b - a) * ((next() >> 11) * 0x1.0p-53); }

 private:
  std::uint64_t s_;
};

localise::Pose random_pose(Rng& rng) {
  std::array<double, 9> v{};
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = rng.uniform(localise::kJointLimits[i].min, localise::kJointLimits[i].max);
  return localise::pose_from_vector(v);
}

// Whether a ball centre at (x, y) on the table would intersect the static box or cylinder (see scene.hpp).
bool collides_with_props(double x, double y, double r) {
  const bool box = x > 0.335 - r && x < 0.385 + r && y > 0.215 - r && y < 0.265 + r;
  const bool cyl = std::hypot(x - 0.48, y + 0.24) < 0.025 + r;
  return box || cyl;
}

std::string frame_stem(std::size_t i, std::size_t total) {
  std::string number = std::to_string(i);
  const std::size_t digits = std::max<std::size_t>(3, std::to_string(total > 0 ? total - 1 : 0).size());
  return "sim_" + std::string(digits > number.size() ? digits - number.size() : 0, '0') + number;
}

}  // namespace

std::optional<LocalisationSample> make_sample(const Scene& scene, const Vector3d& position,
                                              const localise::Pose& pose) {
  LocalisationSample s;
  s.pose = pose;
  s.position = position;
  for (localise::Eye eye : {localise::Eye::left, localise::Eye::right}) {
    if (!scene.ball_in_view(position, pose, eye, 1)) return std::nullopt;
    const cv::Mat seen = scene.object_mask(position, pose, eye, true);
    const cv::Mat whole = scene.object_mask(position, pose, eye, false);
    if (cv::countNonZero(seen) != cv::countNonZero(whole)) return std::nullopt;  // partly hidden by a prop
    const auto c = mask_centroid(seen);
    if (!c) return std::nullopt;
    (eye == localise::Eye::left ? s.left : s.right) = *c;
  }
  return s;
}

SampleWorkspace operating_workspace(const Scene& scene, double margin, double z_above) {
  const SceneOptions& so = scene.options();
  return {so.path_centre_x - so.path_axis_x - margin, so.path_centre_x + so.path_axis_x + margin,
          so.path_centre_y - so.path_axis_y - margin, so.path_centre_y + so.path_axis_y + margin, z_above};
}

SamplePoses parse_sample_poses(const std::string& text) {
  if (text == "operating") return SamplePoses::operating;
  if (text == "random") return SamplePoses::random;
  throw std::invalid_argument("sample poses must be 'operating' or 'random', not '" + text + "'");
}

std::vector<LocalisationSample> make_samples(const Scene& scene, const SampleOptions& o, std::size_t* attempts_out) {
  const bool operating = o.poses == SamplePoses::operating;
  const SampleWorkspace w = o.workspace ? *o.workspace : operating ? operating_workspace(scene) : kRandomWorkspace;
  Rng rng(o.seed);
  std::size_t attempts = 0;
  const double r = scene.options().ball_radius, z0 = scene.options().table_z + r;
  std::vector<LocalisationSample> out;
  out.reserve(o.count);
  for (std::size_t i = 0; i < o.count; ++i) {
    std::optional<LocalisationSample> s;
    for (std::size_t k = 0; !s; ++k) {
      if (k >= o.max_attempts_per_sample)
        throw std::runtime_error("no pose sees the ball in both eyes after " + std::to_string(k) +
                                 " tries; is the workspace in front of the robot?");
      ++attempts;
      const double x = rng.uniform(w.x0, w.x1), y = rng.uniform(w.y0, w.y1), z = z0 + rng.uniform(0, w.z_above);
      // A ball low enough to touch a prop would sit inside it.
      if (z < z0 + 0.08 + r && collides_with_props(x, y, r)) continue;
      // Operating: the head as it moves at some instant, its eyes on the ball wherever it is.
      const localise::Pose pose =
          operating ? scene.tracking_pose(rng.uniform(0, o.time_span), {x, y, z}) : random_pose(rng);
      s = make_sample(scene, {x, y, z}, pose);
    }
    out.push_back(*s);
  }
  if (attempts_out) *attempts_out = attempts;
  return out;
}

std::size_t write_samples(const Scene& scene, const fs::path& file, const SampleOptions& o) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
  std::size_t attempts = 0;
  const auto samples = make_samples(scene, o, &attempts);
  out << kSamplesHeader << "\n";
  out.precision(10);
  for (const auto& s : samples) {
    const auto j = localise::joint_vector(s.pose);
    out << s.left.x() << ',' << s.left.y() << ',' << s.right.x() << ',' << s.right.y();
    for (double q : j) out << ',' << q;
    out << ',' << s.position.x() << ',' << s.position.y() << ',' << s.position.z() << '\n';
  }
  out.flush();
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
  return attempts;
}

std::size_t write_dataset(const Scene& scene, const fs::path& dir, const DatasetOptions& o) {
  if (o.train == 0) throw std::invalid_argument("a dataset needs at least one training frame");
  DatasetWriter writer(dir, {.kind = TargetKind::mask, .validation = o.validation > 0, .owned_prefix = "sim_"});
  Rng rng(o.seed);
  const SceneOptions& so = scene.options();
  const std::size_t total = o.train + o.validation;
  for (std::size_t i = 0; i < total; ++i) {
    Scene::View view;
    for (int tries = 0;; ++tries) {
      if (tries > 1000)
        throw std::runtime_error("cannot place the ball in view for dataset frame " + std::to_string(i));
      const double x = so.path_centre_x + rng.uniform(-0.12, 0.12), y = so.path_centre_y + rng.uniform(-0.22, 0.22);
      if (collides_with_props(x, y, so.ball_radius)) continue;
      const Vector3d ball(x, y, so.table_z + so.ball_radius);
      const double t = rng.uniform(0, 600);
      localise::Pose pose = scene.tracking_pose(t, ball);
      for (int k = 0; k < 3; ++k) {
        const auto& lim = localise::kJointLimits[k];
        pose.head[k] = std::clamp(pose.head[k] + rng.uniform(-4, 4), lim.min, lim.max);
      }
      const localise::Eye eye = rng.next() & 1 ? localise::Eye::right : localise::Eye::left;
      const double gain = rng.uniform(0.85, 1.15);
      const std::uint64_t noise_seed = rng.next();
      if (!scene.ball_in_view(ball, pose, eye, 2)) continue;
      view = scene.render(ball, pose, eye, noise_seed, gain);
      break;
    }
    writer.write(i < o.train ? DatasetPart::train : DatasetPart::validation, frame_stem(i, total), view.image,
                 view.mask);
  }
  std::ofstream readme(dir / "README.txt");
  readme << "Frames rendered by `cgpip sim` (seed " << o.seed << "): " << o.train
         << " training frames (images/, masks/) and " << o.validation
         << " validation frames (validation/images, validation/masks).\n"
            "The object is the orange ball on the wooden table; masks are exact (255 = ball), drawn from the same\n"
            "geometry as the frames. The blue box and the green cylinder are distractors.\n";
  return total;
}

}  // namespace cgpip::fake_robot
