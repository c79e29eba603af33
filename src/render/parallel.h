// Private to the render module: a minimal fork-join loop over independent tasks.
#pragma once

#include <functional>

namespace safevln {

// Runs fn(0) .. fn(num_tasks - 1) on up to num_threads threads (the caller is one of them).
// Tasks are handed out dynamically; callers must make each task's output independent of the
// thread that runs it.
void ParallelFor(int num_tasks, int num_threads, const std::function<void(int)>& fn);

}  // namespace safevln
