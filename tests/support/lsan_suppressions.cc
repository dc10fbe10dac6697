// LeakSanitizer suppressions, linked into every test binary of the sanitizer build
// (-DWARMSTART_SANITIZE=ON). Some OMPL 1.5.2 planners in Debian's libompl do not free every
// state they allocate (RealVectorStateSpace::allocState called from the planner's own data
// structures); the leak is inside the library, not in warmstart.
extern "C" const char* __lsan_default_suppressions() { return "leak:libompl.so\n"; }
