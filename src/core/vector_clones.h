/* PDFRAC: functions that the compiler vectorises, compiled once per instruction-set level.
   GCC on x86-64 Linux: one clone per level, the best one for the CPU picked when the
   library loads (ifunc); elsewhere the compiler's default instruction set. */
#ifndef PDFRAC_CORE_VECTOR_CLONES_H
#define PDFRAC_CORE_VECTOR_CLONES_H

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) &&       \
    !defined(PDFRAC_NO_CLONES)
#define PDFRAC_VECTOR_CLONES                                                                       \
  __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#define PDFRAC_CLONES_ACTIVE
#else
#define PDFRAC_VECTOR_CLONES
#endif

#endif
