# One switch builds the whole tree (libraries, tools and tests) with ASan+UBSan;
# CI runs the test suite once in this configuration.
if(ISC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(ISC_SANITIZED=1)
endif()
