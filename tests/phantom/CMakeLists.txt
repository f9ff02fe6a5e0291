evar_add_test(phantom)
find_package(TBB REQUIRED)  # the determinism test runs the generator on one thread
evar_add_case_test(phantom_cases evar::phantom evar::io evar::carm TBB::tbb)
