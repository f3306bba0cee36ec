import { Component, type ErrorInfo, type ReactNode } from 'react';

interface Props {
  children: ReactNode;
}

interface State {
  error: Error | null;
}

/** Shows a message instead of a blank page when a component throws. */
export class ErrorBoundary extends Component<Props, State> {
  /** Nothing has failed yet. */
  override state: State = { error: null };

  /** Keeps the error so {@link ErrorBoundary.render} can show it. */
  static getDerivedStateFromError(error: Error): State {
    return { error };
  }

  /** Logs the failure for developers. */
  override componentDidCatch(error: Error, info: ErrorInfo): void {
    console.error('ATLAS Web failed:', error, info.componentStack);
  }

  /** The children, or the error's message. */
  override render(): ReactNode {
    if (this.state.error) {
      return (
        <div className="notice" role="alert">
          <strong>ATLAS Web stopped because of an error.</strong>
          <p>{this.state.error.message}</p>
          <p>Reload the page to try again.</p>
        </div>
      );
    }
    return this.props.children;
  }
}
