# The gradient all-reduce of data-parallel training: 2 ranks (threads of one process) over loopback Gloo, for the
# paper preset's 5.88 M parameters and smaller models (what "Training on several machines" in the README projects from).
add_executable(bench_allreduce AllReduceBench.cpp)
target_link_libraries(bench_allreduce PRIVATE ictus_distributed benchmark::benchmark)
ictus_warnings(bench_allreduce)
