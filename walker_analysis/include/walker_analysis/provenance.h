// Where a result came from: the program's version (walker_analysis's package.xml) and the git
// commit it was built from, the command line, and every URDF read (its path and the SHA-256 of
// its bytes). Every JSON output of walker_analysis carries it as "provenance". Nothing here runs
// git or reads a file: the version and commit are compiled in, a URDF is hashed only when read.
#pragma once

#include <string>
#include <vector>

#include "walker_analysis/report.h"

namespace walker_sim {
namespace analysis {
// "0.1.0"; the commit as `git describe --always --dirty` gave it at build time, or "unknown".
const char* packageVersion();
const char* gitCommit();
// The one line of --version: "<program> <version> (git <commit>)".
std::string versionLine(const std::string& program);

// The program's command line (walkerAnalysisMain sets it from argv; runCommand names it when it is
// the command it runs, else the command as called).
void setCommandLine(const std::vector<std::string>& argv);
const std::vector<std::string>& commandLine();

// A URDF that was read for the model (path as given or found, its bytes); thread-safe. The
// record holds each (path, hash) once, in the order read.
void recordUrdfRead(const std::string& path, const std::string& bytes);
// The same by its hash (a merge's shards name theirs).
void recordUrdfHash(const std::string& path, const std::string& sha256);
void clearUrdfReads();

// {"program", "version", "git_commit", "command_line": [argv], "urdfs": [{"path", "sha256"}],
//  "model"}: "model" is "URDF" when a URDF was read, else "built-in table (no URDF read)".
// argv: the command line it names.
Value provenance(const std::string& program, const std::vector<std::string>& argv);

}  // namespace analysis
}  // namespace walker_sim
