#pragma once
// Where the data aploop ships (the source tree's data/: sec/ontology.json,
// sec/effects.json, rules/, scenarios/, camera/) is found at run time. One
// rule for every module, so an installed aploop finds its own copy and a
// build tree finds the sources' copy without configuration.

#include <filesystem>
#include <string>

namespace aploop {

/// The data folder, the first that applies of:
///  1. $APLOOP_DATA_DIR when set and not empty (taken as given, even if it
///     does not exist: the load that follows then names the missing file);
///  2. <folder of the running program>/../share/aploop/data when it is a
///     folder: an installed aploop (P/bin/aploop finds P/share/aploop/data,
///     wherever the prefix P was moved; so do the commands with a program of
///     their own, P/libexec/aploop/<program>);
///  3. the data/ folder of the sources this library was built from, when it
///     is a folder: programs in a build tree.
/// Throws Error naming the places looked at when none applies.
std::filesystem::path data_dir();

/// The rule of data_dir() with its inputs explicit: `env` is the value of
/// APLOOP_DATA_DIR (nullptr when unset), `program` the running program's
/// path (empty when unknown), `source_data` the built-in source data folder.
std::filesystem::path find_data_dir(const char* env, const std::filesystem::path& program,
                                    const std::filesystem::path& source_data);

/// The path of the running program (/proc/self/exe); empty when unknown.
std::filesystem::path program_path();

}  // namespace aploop
