# The campaign runner: thread pool, shards, resume.
add_library(hst_campaign
  campaign_runner.cpp
  slurm_jobs.cpp
  task_pool.cpp
)
target_link_libraries(hst_campaign PUBLIC hst_config hst_results hst_target_runs Threads::Threads)
