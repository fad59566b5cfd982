/* voxshell runtime: VS_API marks the functions the library exports. The library is built with hidden symbol
 * visibility (and, shared, a linker version script), so that only these are visible to a program or driver
 * that links it; tests/check_exported_symbols.cmake lists them against runtime/exported_symbols.txt. */
#ifndef VOXSHELL_EXPORT_H
#define VOXSHELL_EXPORT_H

#if defined(_WIN32)
#define VS_API
#elif defined(__GNUC__) || defined(__clang__)
#define VS_API __attribute__((visibility("default")))
#else
#define VS_API
#endif

#endif /* VOXSHELL_EXPORT_H */
