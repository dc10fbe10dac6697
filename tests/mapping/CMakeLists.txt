warmstart_add_test(esdf_test esdf_test.cc LIBS warmstart_mapping)
