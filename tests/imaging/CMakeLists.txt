# The tests draw their synthetic fluoroscopy with OpenCV.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
evar_add_test(imaging opencv_core opencv_imgproc evar::phantom evar::io)


# The phantom-case suite (tests/imaging/cases/*.cpp): detect_stents on every generated
# case against its truth.json.
evar_add_case_test(imaging_cases evar::imaging evar::phantom evar::io)
