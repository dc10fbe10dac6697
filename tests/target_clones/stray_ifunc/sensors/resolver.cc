// A fixture of the target_clones check: a hand-written ifunc.
static int Plain(int x) { return x; }
extern "C" int (*ResolveSum())(int) { return Plain; }
int Sum(int) __attribute__((ifunc("ResolveSum")));
