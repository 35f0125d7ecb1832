// thicket dataset generate (thicket/experiment/dataset_generation.h).
#include "commands.h"
#include "thicket/experiment/dataset_generation.h"
#include "thicket/perception/feature_set.h"

namespace thicket::app {

void cmd_dataset_generate(const Settings& s, const Common& c, int frames, const std::string& labels,
                          const std::string& groups) {
  const auto names = perception::parse_feature_groups(groups);  // before anything is rendered
  experiment::DatasetLog log;
  log.say = [&](const std::string& line) { say(c, line); };
  log.progress = !c.quiet;
  experiment::generate_dataset(s, frames, labels, names, c.seed, c.out.empty() ? "dataset" : c.out,
                               log);
}

}  // namespace thicket::app
