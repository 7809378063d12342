"""What a person reads: paper-style tables (CSV + Markdown), the study summary, report figures."""
