// hexvolume-render: how it fails. Bad arguments or input are an InputError, a
// rendering that failed on good input a RenderError; main() turns each into its exit
// status and one line on stderr. VTK's errors and warnings are recorded rather than
// printed, so that a failure can be told in that one line.

#ifndef hexvolume_render_Messages_h
#define hexvolume_render_Messages_h

#include "vtkOutputWindow.h"

#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexvolume
{
enum ExitStatus
{
  ExitSuccess = 0,
  ExitRenderFailed = 1,
  ExitBadInput = 2
};

/// Bad arguments or input: exit status 2.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Rendering failed although the input looked good: exit status 1.
class RenderError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// "hexvolume-render: TEXT" on stderr.
void PrintLine(const std::string& text);

/**
 * Until the process ends, an abort() prints the last error VTK reported, as the one
 * line, before the signal ends the process: some of VTK's code reports an error and
 * aborts (vtkXOpenGLRenderWindow when it cannot connect to the X server), and the
 * output window only records it. ResetAbortReport() in a child process that is not to
 * print it.
 */
void ReportLastErrorOnAbort();
void ResetAbortReport();
}

/**
 * Records VTK's errors and warnings, one line each, with their kind; plain text is
 * passed on to stderr at once and debug output dropped. Only the first error since
 * the last TakeError() is kept: later ones are usually its consequences.
 */
class vtkHexVolumeRenderOutputWindow : public vtkOutputWindow
{
public:
  static vtkHexVolumeRenderOutputWindow* New();
  vtkTypeMacro(vtkHexVolumeRenderOutputWindow, vtkOutputWindow);

  enum class Kind
  {
    Error,
    Warning
  };
  struct Message
  {
    Kind Type;
    std::string Text;
  };

  void DisplayText(const char* text) override;

  bool HasError() const;

  /// The first error recorded since the last call, or "" if there was none.
  std::string TakeError();

  /// The first warning held back, or "" (the likely cause when a reader gives up).
  std::string FirstWarning() const;

  /// Print the warnings held back, one line each, and forget them.
  void FlushWarnings();

  ///@{
  /// Everything recorded, taken away / recorded as if VTK had reported it: how the
  /// messages of a reader run in a child process reach the parent's window.
  std::vector<Message> TakeMessages();
  void Record(const Message& message);
  ///@}

protected:
  vtkHexVolumeRenderOutputWindow() = default;
  ~vtkHexVolumeRenderOutputWindow() override = default;

private:
  vtkHexVolumeRenderOutputWindow(const vtkHexVolumeRenderOutputWindow&) = delete;
  void operator=(const vtkHexVolumeRenderOutputWindow&) = delete;

  /// "vtkFoo (0x1234): message" -> "vtkFoo: message", from the last line of a block.
  static std::string OneLine(const char* text);

  // The reference renderer's threads may report at the same time.
  mutable std::mutex Lock;
  std::vector<Message> Messages;
};

#endif
