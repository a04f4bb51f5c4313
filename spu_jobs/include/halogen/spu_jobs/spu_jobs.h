// Umbrella header for halogen::jobs: include this to declare jobs, run them with a counter,
// wait on the counter, and split ranges across workers.
#pragma once

#include "halogen/spu_jobs/counter.h"
#include "halogen/spu_jobs/job_decl.h"
#include "halogen/spu_jobs/parallel_for.h"
#include "halogen/spu_jobs/parallel_reduce.h"
#include "halogen/spu_jobs/scheduler.h"
#include "halogen/spu_jobs/status.h"
