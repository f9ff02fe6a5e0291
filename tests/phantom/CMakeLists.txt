evar_add_test(phantom)
evar_add_case_test(phantom_cases evar::phantom evar::io evar::carm)
