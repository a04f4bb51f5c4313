// Umbrella header for halogen::jobs: include this to declare jobs, run them with a counter,
// wait on the counter, and split ranges across workers.
#pragma once

#include "halogen/spu_jobs/counter.hpp"
#include "halogen/spu_jobs/job_decl.hpp"
#include "halogen/spu_jobs/parallel_for.hpp"
#include "halogen/spu_jobs/parallel_reduce.hpp"
#include "halogen/spu_jobs/scheduler.hpp"
#include "halogen/spu_jobs/status.hpp"
