// A figure's ASCII names as a journal prints them: "Theta_middle(Omega) (deg)" becomes
// "Θ middle(Ω) (°)". The figures and values.json keep the ASCII (they are also data keys and
// file text); only what a plot draws is converted, and only whole words (mustard keeps its mu).
#pragma once
#include <string>

namespace repose {

// Greek names (Theta, Omega, zeta, Delta, dTheta, alpha, beta, gamma, mu, rho, sigma, chi) as
// their letters, "_inf" as infinity, "_c" and "_w" joined to their symbol, another "_word"
// after a symbol as a space, "+-" as plus-minus, "^2" as a superscript, "(deg)" and " deg" as
// the degree sign.
std::string math_text(const std::string& ascii);

}  // namespace repose
