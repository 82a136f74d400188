#pragma once
// Which forage made an output file: the version and the git commit of the
// source it was built from (written at build time by cmake/build_info.cmake).
namespace forage {

const char* forage_version();  // e.g. "0.1.0"
// The full commit hash, "-dirty" appended when the tree had uncommitted
// changes, or "unknown" when built outside a git checkout.
const char* forage_commit();

}  // namespace forage
