# The tests draw their synthetic fluoroscopy with OpenCV; nlohmann_json reads back the
# detections file.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(nlohmann_json 3.10 REQUIRED)
evar_add_test(imaging opencv_core opencv_imgproc evar::phantom evar::io nlohmann_json::nlohmann_json)


# The phantom-case suite (tests/imaging/cases/*.cpp): detect_stents on every generated
# case against its truth.json.
evar_add_case_test(imaging_cases evar::imaging evar::phantom evar::io)
