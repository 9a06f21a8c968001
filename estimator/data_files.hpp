#pragma once
/// Where the shipped data files (the learned motion models, the radar .cfg files, scenes, scenarios) are
/// found at run time. Never a path compiled in: the folder named by the environment variable
/// MRIO_DATA_DIR, else share/mrio beside the running program's bin/ folder. That is the install layout
/// (PREFIX/bin/mrio, PREFIX/share/mrio/models/...), and the build tree mirrors it (build/bin/mrio,
/// build/share/mrio/models -> the repository's models/).

#include <optional>
#include <string>

namespace mrio {

/// For a host program whose own bin/ is not ours (Python loading the mrio module): the folder to use
/// instead of share/mrio beside the program when MRIO_DATA_DIR is not set. Empty: beside the program.
void set_default_data_dir(const std::string& dir);

/// The shipped data folder (MRIO_DATA_DIR, else the default set above, else
/// <program's folder>/../share/mrio). Throws Error naming
/// where it looked and how to point at one when neither is a folder.
std::string shipped_data_dir();

/// The shipped file at this path relative to the data folder (say "models/motion_lstm.mrio"). Throws
/// Error naming the folder and the file when it is not there.
std::string shipped_file(const std::string& relative);

/// As shipped_file, but nothing instead of an error (for showing a default without requiring it).
std::optional<std::string> find_shipped_file(const std::string& relative);

}  // namespace mrio
