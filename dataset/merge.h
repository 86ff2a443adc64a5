// `ldy merge`: the shards of one `ldy generate --shard` run joined into one
// dataset folder, byte-identical to the folder one process would have
// written (docs/datasets.md).
#pragma once

#include <string>
#include <vector>

namespace ldy::dataset {

struct MergeSummary {
  int sequences = 0;
  int images = 0;
};

// Checks that the shards are finished, belong to one run and hold all of its
// sequences once, then copies them (each file checked and renamed into place)
// and finalises. A merge that failed is run again with the same shards into
// the same folder. Throws RefusedRequest (dataset/refused_request.h) for no
// shards or an output folder that holds something else, and
// std::runtime_error naming the shard or folder for any other problem.
MergeSummary merge(const std::string& out_dir, const std::vector<std::string>& shard_dirs);

}  // namespace ldy::dataset
