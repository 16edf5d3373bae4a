# Unit tests of components/analysis (imaging). Validation cases are registered by the component.
mush_add_catch_test(test_analysis_image_io test_image_io.cpp LIBS mush_analysis TIFF::TIFF
                    LABELS analysis TIMEOUT 60)
mush_add_catch_test(test_analysis_dic test_dic.cpp LIBS mush_analysis LABELS analysis TIMEOUT 60)
mush_add_catch_test(test_analysis_experiment_profiles test_experiment_profiles.cpp LIBS mush_analysis
                    LABELS analysis TIMEOUT 60)
mush_add_catch_test(test_analysis_synth_xip test_synth_xip.cpp LIBS mush_analysis LABELS analysis
                    TIMEOUT 60)
mush_add_catch_test(test_analysis_paper_geometry test_paper_geometry.cpp LIBS mush_analysis_paper
                    LABELS analysis TIMEOUT 60)
mush_add_catch_test(test_analysis_paper_run test_paper_run.cpp LIBS mush_analysis_paper
                    LABELS analysis TIMEOUT 60)
mush_add_catch_test(test_analysis_plate_softening test_plate_softening.cpp LIBS mush_analysis_paper
                    LABELS analysis TIMEOUT 60)
mush_add_catch_test(test_analysis_drift_registration test_drift_registration.cpp LIBS mush_analysis
                    LABELS analysis TIMEOUT 60)
