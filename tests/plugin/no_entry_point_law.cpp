// A shared library that is not a law plugin: it exports no scara_control_law_plugin.
extern "C" int scara_not_a_law(void) { return 0; }
