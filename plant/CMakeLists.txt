add_library(hst_plant
  cvode_plant.cpp
  parameter_uncertainty.cpp
)
target_link_libraries(hst_plant
  PUBLIC hst_core SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
         SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
