// A fixture of the target_clones check: a clone attribute written out, not through the macro.
__attribute__((target_clones("avx2", "default"))) int Twice(int x) { return 2 * x; }
