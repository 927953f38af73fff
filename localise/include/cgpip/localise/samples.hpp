#pragma once
// Localisation training samples (thesis section 3.5, "Collecting the Dataset"): where an object appears in both
// camera images, the robot's nine head and torso joints at that moment, and where the object really was.
//
// The file is CSV with one header line and exactly these columns, in this order:
//   xL,yL,xR,yR,neck0,neck1,neck2,eye0,eye1,eye2,torso0,torso1,torso2,X,Y,Z
// pixels, degrees (as /<robot>/head/state:o and /<robot>/torso/state:o give them) and metres. `cgpip sim` writes
// this form from its ground truth; `cgpip localise train` reads it.

#include <array>
#include <filesystem>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace cgpip::localise {

inline constexpr std::array<std::string_view, 16> sample_columns = {
    "xL",   "yL",   "xR",     "yR",     "neck0",  "neck1", "neck2", "eye0",
    "eye1", "eye2", "torso0", "torso1", "torso2", "X",     "Y",     "Z"};

struct Sample {
  std::array<double, 4> pixels{};  // xL, yL, xR, yR
  std::array<double, 9> joints{};  // neck0-2, eye0-2 (head/state:o), torso0-2 (torso/state:o), degrees
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // X, Y, Z in metres
};

// A malformed sample file. what() reads "FILE:LINE:COLUMN: message" (column 0 when a whole line is wrong),
// so an editor can jump to it.
class SampleFileError : public std::runtime_error {
 public:
  SampleFileError(std::string file, std::size_t line, std::size_t column, const std::string& message);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }      // 1-based
  std::size_t column() const { return column_; }  // 1-based field number; 0: the line as a whole

 private:
  std::string file_;
  std::size_t line_, column_;
};

// Blank lines are skipped, CRLF is accepted and spaces around a field are ignored; anything else that is not a
// finite number where one belongs is an error. The header must match `sample_columns` exactly.
std::vector<Sample> read_samples(const std::filesystem::path& file);
std::vector<Sample> parse_samples(std::istream& in, const std::string& name);

// Numbers are written in their shortest round-trip form: reading a written file gives back the same doubles.
void write_samples(const std::filesystem::path& file, const std::vector<Sample>& samples);
void write_samples(std::ostream& out, const std::vector<Sample>& samples);

}  // namespace cgpip::localise
