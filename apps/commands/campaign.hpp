#pragma once
// `irk campaign run|show|report`: randomized episodes on a Dask cluster with their results in SQLite
// (docs/campaign.md). The campaign is Python (the package irk.campaign, on Dask distributed); this
// command runs it with the Python irk was built for, on the irk package beside this irk.

#include <string>
#include <vector>

namespace irk::apps {

/// Replaces this process with `python3 -m irk.campaign ARGS` (its exit code is the command's).
/// @throws InputError when irk was built without its Python module or the package is not found.
[[noreturn]] void runCampaign(const std::vector<std::string>& args);

}  // namespace irk::apps
