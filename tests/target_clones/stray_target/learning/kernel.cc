// A fixture of the target_clones check: a per-function target among other attributes.
__attribute__((noinline, target("avx2"))) int Twice(int x) { return 2 * x; }
