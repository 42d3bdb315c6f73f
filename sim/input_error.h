// Errors caused by bad input (files, names, values) rather than by a bug.
//
// Every function of the simulator that reads outside data throws InputError with a
// message that names the input and the problem; the command-line program turns it
// into one line on stderr and exit code 2.
#ifndef HANDLOOP_SIM_INPUT_ERROR_H_
#define HANDLOOP_SIM_INPUT_ERROR_H_

#include <stdexcept>
#include <string>

namespace handloop::sim {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace handloop::sim

#endif  // HANDLOOP_SIM_INPUT_ERROR_H_
