#include "Messages.h"

#include "vtkObjectFactory.h"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>
#include <iostream>

#include <unistd.h>

namespace
{
// The line as it may be printed: messages quote names and keywords from the file, and a
// corrupt file's bytes would break it (a carriage return, a form feed, U+2028) or the
// terminal. Control characters, the C1 and line/paragraph separators and bytes that are
// not UTF-8 become \xNN; other UTF-8 (a path's accents) is kept.
std::string Printable(const std::string& text)
{
  std::string out;
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  auto escape = [&out](unsigned char c) {
    const char* hex = "0123456789abcdef";
    out += "\\x";
    out += hex[c >> 4];
    out += hex[c & 15];
  };
  for (std::size_t i = 0; i < n;)
  {
    const unsigned char c = s[i];
    if (c < 0x80)
    {
      if (c < 0x20 || c == 0x7f)
      {
        escape(c);
      }
      else
      {
        out += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    // The length of a well-formed UTF-8 sequence starting here, 0 if there is none.
    const std::size_t length = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    bool ok = length > 0 && i + length <= n;
    for (std::size_t k = 1; ok && k < length; ++k)
    {
      ok = (s[i + k] & 0xc0) == 0x80;
    }
    if (ok && length == 3)
    {
      // No overlong forms, no surrogates.
      ok = !(c == 0xe0 && s[i + 1] < 0xa0) && !(c == 0xed && s[i + 1] >= 0xa0);
    }
    if (ok && length == 4)
    {
      ok = !(c == 0xf0 && s[i + 1] < 0x90) && !(c == 0xf4 && s[i + 1] >= 0x90);
    }
    // C1 controls (U+0080..U+009F, NEL among them) and U+2028, U+2029 break lines too.
    const bool separator = ok &&
      ((length == 2 && c == 0xc2 && s[i + 1] < 0xa0) ||
        (length == 3 && c == 0xe2 && s[i + 1] == 0x80 && (s[i + 2] == 0xa8 || s[i + 2] == 0xa9)));
    if (!ok || separator)
    {
      escape(c);
      ++i;
      continue;
    }
    out.append(text, i, length);
    i += length;
  }
  return out;
}
}

void hexvolume::PrintLine(const std::string& text)
{
  std::cerr << "hexvolume-render: " << Printable(text) << "\n";
}

namespace
{
// The line an abort prints, formatted when the error is recorded: a signal handler may
// only write() what is ready. Two buffers, so that the handler never sees one half made.
char AbortLines[2][1024];
std::atomic<int> AbortLine{ -1 };

void PrepareAbortLine(const std::string& error)
{
  const int next = AbortLine.load() == 0 ? 1 : 0;
  const std::string line = "hexvolume-render: " + Printable(error) + " (then aborted)\n";
  const std::size_t n = std::min(line.size(), sizeof(AbortLines[next]) - 1);
  std::memcpy(AbortLines[next], line.data(), n);
  AbortLines[next][n] = '\0';
  AbortLines[next][n - 1] = '\n';
  AbortLine.store(next);
}

extern "C" void PrintAbortLine(int signal)
{
  const int line = AbortLine.load();
  if (line >= 0)
  {
    const ssize_t ignored = write(STDERR_FILENO, AbortLines[line], std::strlen(AbortLines[line]));
    (void)ignored;
  }
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}
}

void hexvolume::ReportLastErrorOnAbort()
{
  std::signal(SIGABRT, PrintAbortLine);
}

void hexvolume::ResetAbortReport()
{
  std::signal(SIGABRT, SIG_DFL);
}

vtkStandardNewMacro(vtkHexVolumeRenderOutputWindow);

void vtkHexVolumeRenderOutputWindow::DisplayText(const char* text)
{
  std::lock_guard<std::mutex> guard(this->Lock);
  switch (this->GetCurrentMessageType())
  {
    case MESSAGE_TYPE_ERROR:
      this->Messages.push_back({ Kind::Error, OneLine(text) });
      PrepareAbortLine(this->Messages.back().Text);
      break;
    case MESSAGE_TYPE_WARNING:
    case MESSAGE_TYPE_GENERIC_WARNING:
      this->Messages.push_back({ Kind::Warning, OneLine(text) });
      break;
    case MESSAGE_TYPE_TEXT:
      std::cerr << OneLine(text) << "\n";
      break;
    case MESSAGE_TYPE_DEBUG:
      break;
  }
}

bool vtkHexVolumeRenderOutputWindow::HasError() const
{
  std::lock_guard<std::mutex> guard(this->Lock);
  return std::any_of(this->Messages.begin(), this->Messages.end(),
    [](const Message& m) { return m.Type == Kind::Error; });
}

std::string vtkHexVolumeRenderOutputWindow::TakeError()
{
  std::lock_guard<std::mutex> guard(this->Lock);
  auto isError = [](const Message& m) { return m.Type == Kind::Error; };
  const auto first = std::find_if(this->Messages.begin(), this->Messages.end(), isError);
  const std::string error = first == this->Messages.end() ? std::string() : first->Text;
  this->Messages.erase(
    std::remove_if(this->Messages.begin(), this->Messages.end(), isError), this->Messages.end());
  return error;
}

std::string vtkHexVolumeRenderOutputWindow::FirstWarning() const
{
  std::lock_guard<std::mutex> guard(this->Lock);
  for (const Message& m : this->Messages)
  {
    if (m.Type == Kind::Warning)
    {
      return m.Text;
    }
  }
  return std::string();
}

void vtkHexVolumeRenderOutputWindow::FlushWarnings()
{
  std::lock_guard<std::mutex> guard(this->Lock);
  auto isWarning = [](const Message& m) { return m.Type == Kind::Warning; };
  for (const Message& m : this->Messages)
  {
    if (isWarning(m))
    {
      hexvolume::PrintLine("warning: " + m.Text);
    }
  }
  this->Messages.erase(
    std::remove_if(this->Messages.begin(), this->Messages.end(), isWarning), this->Messages.end());
}

std::vector<vtkHexVolumeRenderOutputWindow::Message> vtkHexVolumeRenderOutputWindow::TakeMessages()
{
  std::lock_guard<std::mutex> guard(this->Lock);
  std::vector<Message> taken;
  taken.swap(this->Messages);
  return taken;
}

void vtkHexVolumeRenderOutputWindow::Record(const Message& message)
{
  std::lock_guard<std::mutex> guard(this->Lock);
  this->Messages.push_back(message);
}

std::string vtkHexVolumeRenderOutputWindow::OneLine(const char* text)
{
  std::string s = text ? text : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r'))
  {
    s.pop_back();
  }
  const size_t nl = s.find_last_of('\n');
  s = nl == std::string::npos ? s : s.substr(nl + 1);
  // The object's address means nothing to the reader of one line.
  const size_t paren = s.find(" (0x");
  const size_t close = s.find("): ", paren == std::string::npos ? 0 : paren);
  if (paren != std::string::npos && close != std::string::npos)
  {
    s = s.substr(0, paren) + s.substr(close + 1);
  }
  return s;
}
