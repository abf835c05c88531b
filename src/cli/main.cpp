// dzbrief: safe canopy landing patterns and briefing sheets for a dropzone.

#include <ompl/util/Console.h>

#include "cli/command_line.h"

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  dzbrief::CommandLine command_line;
  return command_line.run(argc, argv);
}
