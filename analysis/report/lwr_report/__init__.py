"""lwr-report as a package: figures and tables from lwr-sim / lwr-batch files.

io (reading the files, summary.csv), style (labels, units, colours, save),
kinematics (the arm for the scene figure), run_figures (one run's figures),
batch_figures (trade-off, heat maps, histograms), detection_figures (ROC),
integrator_figures (the integrator study) and cli (the command line; the
launcher build/bin/lwr-report runs cli.main).
"""
