# The programs beside the library: the evaluation tool (hammer-eval) and the
# soak program.
add_subdirectory(eval)
add_subdirectory(soak)
