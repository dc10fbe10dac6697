// A fixture of the target_clones check: a hand-written ifunc, after lines that would shift a
// naive line count: an unbalanced [ and a ; in a string, and a blank line.
static const char* kOpen = "[;";  // unbalanced [

static int Plain(int x) { return x; }
extern "C" int (*ResolveSum())(int) { return Plain; }
int Sum(int) __attribute__((ifunc("ResolveSum")));
