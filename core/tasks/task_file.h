#pragma once
// Reading task files (JSON, format "synergos-task", docs/tasks.md).

#include <string>
#include <vector>

#include "core/tasks/task.h"

namespace synergos::tasks {

/// Reads a task file and its scene (the scene path is relative to the task file's folder). The
/// scene's frames are copied into the task; objects marked in_scene must exist in the scene.
/// @throws InvalidArgument "file: field: what was expected, what was given" for anything
///         malformed (unknown fields included); NotFound if the file cannot be opened.
Task LoadTask(const std::string& path);

/// As LoadTask, from the file's text. `source` names it in errors, `base_dir` resolves the scene.
Task ParseTask(const std::string& json_text, const std::string& source, const std::string& base_dir);

/// The task files (*.json) of a folder, sorted by name.
std::vector<std::string> ListTaskFiles(const std::string& folder);

}  // namespace synergos::tasks
