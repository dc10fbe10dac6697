// A shared library without the plugin entry point, for registry_test.
extern "C" int not_a_warmstart_plugin() { return 42; }
