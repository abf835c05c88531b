#pragma once
// Progress messages on stderr ("[3/16] wind-090-10kt: verified"), which -q
// silences. Errors and results are not progress: they always print.

#include <string>

namespace dzbrief {

void setProgressQuiet(bool quiet);
/// Prints "dzbrief: LINE" (thread-safe) unless progress is quiet.
void progress(const std::string& line);

}  // namespace dzbrief
