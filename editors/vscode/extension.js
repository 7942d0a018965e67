// The VS Code client of `navsim lsp`: it starts the server over stdio for
// every `.nav` file and restarts it when the configured path changes.
const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function start() {
  const command = vscode.workspace.getConfiguration("navsim").get("server.path", "navsim");
  const run = { command, args: ["lsp"], transport: TransportKind.stdio };
  client = new LanguageClient(
    "navsim",
    "navsim language server",
    { run, debug: run },
    { documentSelector: [{ scheme: "file", language: "navsim" }, { scheme: "untitled", language: "navsim" }] }
  );
  return client.start();
}

async function activate(context) {
  context.subscriptions.push(
    vscode.workspace.onDidChangeConfiguration(async (event) => {
      if (event.affectsConfiguration("navsim.server.path")) {
        await deactivate();
        await start();
      }
    })
  );
  await start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
