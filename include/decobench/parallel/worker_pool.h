// Runs independent jobs in forked worker processes (each with its own simulation, GL context and
// writers) and hands their results to the parent as they finish. Used by `decobench generate` and
// `decobench eval`: job j always goes to worker j mod n, and a job's result depends only on the
// job, so the outcome is the same for any number of workers.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace decobench::parallel {

// What a worker process does. Every member may be empty.
struct WorkerBody {
  std::function<void()> setup;                // once, in the worker, before its first job
  std::function<std::string(int job)> run;    // per job; the returned bytes go to the parent
  std::function<void(int job)> after_report;  // per job, after its result reached the pipe
  std::function<void()> finish;               // once, after the worker's last job
};

// A worker that did not finish: who, why (exit code, signal or the exception it reported), and
// the jobs it left undone.
struct WorkerFailure {
  std::string description;
  std::vector<int> unfinished;
};

// The number of workers for `requested` (0 = one per online core), at most `jobs` and at least 1.
// Throws std::invalid_argument for a negative request.
int ResolveWorkers(int requested, int jobs);

// Runs `jobs` in `workers` forked processes (in this process when workers <= 1); `on_result`
// runs in the parent, in arrival order, with each finished job and the bytes `body.run` returned.
// An exception thrown by `body` ends that worker (reported in its failure); an exception thrown by
// `on_result` stops every worker and propagates. Returns the workers that crashed or failed.
std::vector<WorkerFailure> RunInWorkers(
    const std::vector<int>& jobs, int workers, const WorkerBody& body,
    const std::function<void(int job, const std::string& result)>& on_result);

}  // namespace decobench::parallel
