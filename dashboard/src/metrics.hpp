#pragma once
// The Prometheus text exposition format (version 0.0.4): families of samples with labels.

#include <string>
#include <utility>
#include <vector>

namespace cgpip::dashboard {

struct Sample {
  std::vector<std::pair<std::string, std::string>> labels;
  double value = 0;
};

struct Family {
  std::string name, help, type;  // type: counter or gauge
  std::vector<Sample> samples;
};

// Label values are escaped (backslash, double quote, newline) as the format asks; names are ours.
std::string prometheus_text(const std::vector<Family>& families);

}  // namespace cgpip::dashboard
