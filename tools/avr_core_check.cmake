# Compiles each core header on its own, and all of them together with a
# float instantiation of the module controller, for the ATmega2560.
# Inputs: AVR_GXX, INCLUDE_DIR, HEADERS ("|"- or ";"-separated), WORK_DIR.
file(MAKE_DIRECTORY ${WORK_DIR})
string(REPLACE "|" ";" HEADERS "${HEADERS}")
set(FLAGS -std=c++14 -mmcu=atmega2560 -Os -Wall -Wextra -Werror -Wshadow -fno-exceptions -fno-rtti)
set(all "")
foreach(h ${HEADERS})
  get_filename_component(name ${h} NAME_WE)
  file(RELATIVE_PATH rel ${INCLUDE_DIR} ${h})
  file(WRITE ${WORK_DIR}/${name}.cpp "#include \"${rel}\"\n")
  string(APPEND all "#include \"${rel}\"\n")
  execute_process(COMMAND ${AVR_GXX} ${FLAGS} -I${INCLUDE_DIR} -c ${WORK_DIR}/${name}.cpp -o ${WORK_DIR}/${name}.o
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "core header ${rel} does not compile for atmega2560:\n${err}")
  endif()
endforeach()
string(APPEND all "
int main() {
  htetro::ModuleController<float> c;
  c.set_shape(htetro::Shape::S);
  const float beta[4] = {0.1f, 0.2f, -0.3f, 0.4f};
  htetro::ModuleCommand<float> o = c.step(htetro::BodyTwist<float>{0.2f, 0.05f, 0.3f}, beta, 0.02f);
  htetro::BodyTwist<float> fk;
  const float phi[4] = {0, 0, 0, 0};
  htetro::forward_kinematics(c.geometry(), phi, o.speed, &fk);
  htetro::RobotParams<float> p;
  htetro::IcrCommand<float> ic = htetro::locate_icr(htetro::Vec2<float>{0.1f, 0.2f}, 0.3f, p);
  // Transformation: plan on the constant graph, one hinge-move tick.
  const htetro::TransformPlan plan = htetro::plan_on_graph(
      htetro::default_transition_graph(), htetro::hinge_angles_deg(htetro::Shape::I),
      htetro::hinge_angles_deg(htetro::Shape::T));
  const float h[3] = {0.0f, 1.2f, 0.0f};
  const float rate_max = htetro::hinge_rate_limit(h, 1, p, 0.6f);
  const float w = htetro::hinge_rate_command(0.4f, 0.1f, 0.02f, rate_max, 0.5f);
  htetro::HingeMoveCommand<float> hm = htetro::hinge_move_command(h, 1, w, beta, p);
  const float w_est = htetro::estimate_hinge_rate(h, 1, beta, hm.left, hm.right, p);
  return static_cast<int>(o.wheels.left[0] + fk.vx + ic.radius_d + hm.left[2] + w_est) + plan.step_count;
}
")
file(WRITE ${WORK_DIR}/all.cpp "${all}")
execute_process(COMMAND ${AVR_GXX} ${FLAGS} -I${INCLUDE_DIR} ${WORK_DIR}/all.cpp -o ${WORK_DIR}/all.elf -lm
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "core does not link for atmega2560:\n${err}")
endif()
list(LENGTH HEADERS n)
message(STATUS "core: ${n} headers compile for atmega2560")
