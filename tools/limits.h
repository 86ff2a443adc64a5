// Limits on what the commands accept, in one place.
#pragma once

namespace ldy::tools {

// Worker threads: more is a typo (a 2-core machine ran `ldy generate
// --threads 100000` for 30 s at a load of 2000, and `ldy track` crashed in
// TBB's teardown).
constexpr int kMaxThreads = 256;

}  // namespace ldy::tools
