# voxshell's version, in one place: the project, the runtime's CMake package and the generated
# voxshell/version.h (VS_VERSION_STRING, which the CLI's --version and every file's build parameters carry)
# all take it from here.
set(VOXSHELL_VERSION 0.1.0)
